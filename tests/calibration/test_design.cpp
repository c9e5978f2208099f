// The inverse-design engine (calibration/design.hpp) on the steel strip with a tip mass
// (examples/design/strip-tip-mass.toml, 60 x 4 quad8, solves in well under a second):
//  * three frequency targets moved 10-15 % from the start are reached within the 1 % tolerance, checked
//    by an independent solve of the model built from the design's values (not the engine's cache);
//  * elasticities against closed form: every frequency of a linear model scales as sqrt(E), so
//    d ln f / d ln E = 1/2 for every target (exact; analytic sensitivities, tolerance 1e-6 for the
//    element-derivative round-off), and a point mass on the torsion axis without rotary inertia does not
//    enter a torsion mode's kinetic energy, so d ln f1T / d ln M = 0 (1e-3: the attach link's offset);
//  * a target no parameter set in the bounds can reach is reported not reachable, with the closest
//    design at a bound, never a silent best effort;
//  * a total-mass constraint that excludes the unconstrained route is kept.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "calibration/design.hpp"
#include "fem/assembly.hpp"
#include "io/model_input.hpp"
#include "modal/modal_analysis.hpp"
#include "modal/mode_labels.hpp"

namespace {
using namespace halewing;
using namespace halewing::calibration;

const std::string kModel = HALEWING_SOURCE_DIR "/examples/design/strip-tip-mass.toml";

struct Problem {
  std::vector<Parameter> params;
  ModelBuilder build;
};

Problem setup(std::vector<Parameter> params) {
  Problem s;
  s.params = params;
  s.build = [params](const std::vector<double>& v) {
    std::vector<std::pair<std::string, double>> o;
    for (size_t k = 0; k < params.size(); ++k) o.emplace_back(params[k].key, v[k]);
    return io::read_model(kModel, o);
  };
  return s;
}

const Parameter kE{"material.steel.E", 1.5e11, 2.6e11, 200e9, {}};
const Parameter kT{"section.strip.thickness", 0.9e-3, 1.8e-3, 1.27e-3, {}};
const Parameter kM{"point_mass.1.mass", 0.005, 0.05, 0.020, {}};

// Frequency of the mode labelled `label`, from a fresh build and solve (independent of the engine).
double independent_hz(const ModelBuilder& build, const std::vector<double>& values, const std::string& label) {
  const fem::Model m = build(values);
  const modal::ModalResult r = modal::run_modal(m);
  const auto ids = modal::identify_modes(m.mesh, r);
  for (size_t j = 0; j < ids.size(); ++j)
    if (ids[j].label == label) return r.frequencies_hz[j];
  return NAN;
}

TEST(Design, StripReachesThreeMovedTargetsCheckedByAnIndependentSolve) {
  Problem s = setup({kE, kT, kM});
  ModalEvaluator ev(s.build, s.params);
  const auto p0 = ev.solve({kE.start, kT.start, kM.start});
  std::vector<FrequencyTarget> targets;
  // 1B up 15 %, 1C down 10 %, 1T up 12 %: needs all three parameters (E scales all, t moves 1B and 1T,
  // the tip mass moves the bending modes only).
  for (auto [label, factor] : {std::pair{"1B", 1.15}, {"1C", 0.90}, {"1T", 1.12}}) {
    const int j = mode_with_label(*p0, label);
    ASSERT_GE(j, 0) << label;
    targets.push_back({label, factor * p0->result.frequencies_hz[j]});
  }
  DesignProblem problem{targets, {}, {}, 0};
  const DesignResult r = design(ev, s.build, problem);
  EXPECT_TRUE(r.reached) << r.message;
  for (size_t i = 0; i < targets.size(); ++i) {
    const double f = independent_hz(s.build, r.values, targets[i].label);
    EXPECT_NEAR(f / targets[i].hz, 1.0, 0.01) << targets[i].label;
    EXPECT_NEAR(f, r.achieved_hz[i], 1e-9 * f) << targets[i].label;
  }
  // Closed form: f ~ sqrt(E) for every mode.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.elasticity(i, 0), 0.5, 1e-6) << targets[i].label;
  // The on-axis tip mass without rotary inertia: no share in the torsion mode.
  EXPECT_NEAR(r.elasticity(2, 2), 0.0, 1e-3);
  EXPECT_LT(r.elasticity(0, 2), -0.1);  // the tip mass lowers 1B
  EXPECT_TRUE(r.warnings.empty());
}

TEST(Design, UnreachableTargetIsReportedWithTheClosestDesign) {
  // 1B twice the start: f1B grows with t (about t^1.5 against the fixed tip mass) and falls with M; at
  // t = 1.4 mm and M = 15 g the strip stays well below.
  Parameter t{"section.strip.thickness", 1.1e-3, 1.4e-3, 1.27e-3, {}};
  Parameter m{"point_mass.1.mass", 0.015, 0.03, 0.020, {}};
  Problem s = setup({t, m});
  ModalEvaluator ev(s.build, s.params);
  const auto p0 = ev.solve({t.start, m.start});
  const double f1b = p0->result.frequencies_hz[mode_with_label(*p0, "1B")];
  DesignOptions o;
  o.starts = 2;
  const DesignResult r = design(ev, s.build, {{{"1B", 2 * f1b}}, {}, {}, 0}, o);
  EXPECT_FALSE(r.reached);
  EXPECT_NE(r.message.find("not reachable"), std::string::npos) << r.message;
  // The closest design is the stiffest, lightest corner.
  EXPECT_NEAR(r.values[0], t.upper, 1e-6 * (t.upper - t.lower));
  EXPECT_NEAR(r.values[1], m.lower, 1e-6 * (m.upper - m.lower));
  EXPECT_TRUE(r.at_bound[0] && r.at_bound[1]);
  EXPECT_LT(r.achieved_hz[0], 2 * f1b);
  EXPECT_GT(r.achieved_hz[0], f1b);
}

TEST(Design, TotalMassConstraintIsKept) {
  // 1B down 12 %: adding tip mass is the easy route, but the total mass may not grow: the design must
  // thin the strip instead.
  Problem s = setup({kT, kM});
  ModalEvaluator ev(s.build, s.params);
  const auto p0 = ev.solve({kT.start, kM.start});
  const double f1b = p0->result.frequencies_hz[mode_with_label(*p0, "1B")];
  const double m0 = p0->result.system.total_mass;
  DesignProblem problem{{{"1B", 0.88 * f1b}}, {}, {}, 0.98 * m0};
  const DesignResult r = design(ev, s.build, problem);
  EXPECT_TRUE(r.reached) << r.message;
  const double mass = fem::assemble(s.build(r.values)).total_mass;
  EXPECT_LE(mass, 0.98 * m0 * (1 + 1e-6));
  EXPECT_NEAR(independent_hz(s.build, r.values, "1B") / (0.88 * f1b), 1.0, 0.01);
  ASSERT_EQ(r.constraints.size(), 1u);
  EXPECT_TRUE(r.constraints[0].satisfied);
  EXPECT_LT(r.values[0], kT.start);
}

// 1B up 5 % while 1T stays out of a band it would fall into by E alone. At the start the elasticities
// (design --evaluate-only) are d ln f/d ln E = 1/2 for both, d ln f/d ln t = 1.296 (1B) and 0.955 (1T).
// E alone (+10.3 %) moves 1T by +5 %, inside [0.97, 1.065] f1T: the band forces the trade. To linear
// order the route above the band needs t <= 0.959 t0 with E = 246 GPa (inside the 260 GPa bound); the
// route below needs t >= 1.26 t0 with E = 121 GPa (outside the 150 GPa bound), so the design must thin
// the strip and stiffen the steel. (The first version's band, [0.97, 1.10], needs E = 314 GPa or
// 121 GPa: no design in the bounds reaches it, and the engine said so.)
TEST(Design, BandConstraintMovesTheModeOutOfTheBand) {
  Problem s = setup({kE, kT});
  ModalEvaluator ev(s.build, s.params);
  const auto p0 = ev.solve({kE.start, kT.start});
  const double f1b = p0->result.frequencies_hz[mode_with_label(*p0, "1B")];
  const double f1t = p0->result.frequencies_hz[mode_with_label(*p0, "1T")];
  const double lo = 0.97 * f1t, hi = 1.065 * f1t;
  DesignProblem problem{{{"1B", 1.05 * f1b}}, {}, {{"1T", lo, hi}}, 0};
  const DesignResult r = design(ev, s.build, problem);
  EXPECT_TRUE(r.reached) << r.message;
  const double t = independent_hz(s.build, r.values, "1T");
  EXPECT_TRUE(t <= lo * (1 + 1e-5) || t >= hi * (1 - 1e-5)) << t / f1t;
  EXPECT_NEAR(independent_hz(s.build, r.values, "1B") / (1.05 * f1b), 1.0, 0.01);
  EXPECT_GT(r.values[0], 1.15 * kE.start);  // beyond the E-only design (+10.3 %)
  EXPECT_LT(r.values[1], kT.start);         // thinner
}

TEST(Design, ParameterNoTargetDependsOnIsWarned) {
  Problem s = setup({kT, kM});
  ModalEvaluator ev(s.build, s.params);
  const auto p0 = ev.solve({kT.start, kM.start});
  const double f1t = p0->result.frequencies_hz[mode_with_label(*p0, "1T")];
  DesignOptions o;
  o.evaluate_only = true;
  const DesignResult r = design(ev, s.build, {{{"1T", f1t}}, {}, {}, 0}, o);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("point_mass.1.mass"), std::string::npos) << r.warnings[0];
  EXPECT_TRUE(r.reached);  // the start meets its own frequency
  EXPECT_EQ(r.solves, 1);  // evaluate-only: one solve, analytic sensitivities
}

}  // namespace
