// FE-vs-beam mode-shape comparison: the uniform-spar frequencies f_ub, the polynomial fit, and the
// spar strip with and without a tip store against uniform-beam theory (eqs 2.5-2.7).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "fem/model.hpp"
#include "modal/beam_theory.hpp"
#include "modal/modal_analysis.hpp"
#include "modal/mode_labels.hpp"
#include "modal/shape_compare.hpp"

#include "plate_models.hpp"

using namespace halewing;

namespace {
constexpr double kPi = std::numbers::pi;
using test::plate_mesh;
using test::plate_model;

const fem::Material kSteel{"steel", 200e9, 0.3, 7850.0};
constexpr double kL = 0.4508, kB = 0.0127, kT = 0.00127;

// First mode carrying each label.
std::map<std::string, int> first_by_label(const fem::Model& model, const modal::ModalResult& r) {
  std::map<std::string, int> m;
  const auto ids = modal::identify_modes(model.mesh, r);
  for (int k = 0; k < int(ids.size()); ++k)
    if (!m.count(ids[k].label)) m[ids[k].label] = k;
  return m;
}

// The store of the reference data: the dissertation's pair of point masses M/2 at y = +/- d with
// M d^2 = I_phi is, for a rigid tip, one point mass M on the axis with Ixx = Izz = I_phi (the pair's
// inertia about x and about z; about y it has none).
void add_store(fem::Model& model, double M, double Iphi) {
  fem::PointMass p;
  p.position = {kL, 0.0, 0.0};
  p.mass = M;
  p.inertia = Eigen::Vector3d(Iphi, 0.0, Iphi).asDiagonal();
  p.attach = "tip";
  model.point_masses.push_back(p);
}
}  // namespace

// f_ub of the un-notched spar: closed forms computed here independently of beam_theory's roots.
TEST(ShapeCompare, UniformSparFrequencies) {
  const auto f = modal::uniform_beam_frequencies({});
  const double c = std::sqrt(kSteel.E * kT * kT / (12 * kSteel.rho)) / (2 * kPi * kL * kL);
  EXPECT_NEAR(f.at("1B"), 1.8751041 * 1.8751041 * c, 1e-6 * f.at("1B"));
  EXPECT_NEAR(f.at("1B"), 5.10, 0.01);  // docs/usage.md sweep.json example
  EXPECT_NEAR(f.at("2B") / f.at("1B"), std::pow(4.6940911 / 1.8751041, 2), 1e-6);
  EXPECT_NEAR(f.at("1C") / f.at("1B"), kB / kT, 1e-9);  // EI_lag / EI_flap = (b/t)^2
  // St Venant torsion with the thin-rectangle J = b t^3/3 (1 - 0.630 t/b) (Roark; good to 0.1 %
  // for b/t = 10) and Ip = rho b t (b^2 + t^2)/12.
  const double J = kB * kT * kT * kT / 3 * (1 - 0.630 * kT / kB);
  const double f1T = 1 / (4 * kL) * std::sqrt(kSteel.G() * J / (kSteel.rho * kB * kT * (kB * kB + kT * kT) / 12));
  EXPECT_NEAR(f.at("1T") / f1T, 1.0, 2e-3);
}

TEST(ShapeCompare, PolynomialFitIsExactForPolynomials) {
  std::vector<double> x, y;
  auto p = [](double s) { return 1 - 2 * s + 3 * std::pow(s, 4) - 0.5 * std::pow(s, 7) + 0.25 * std::pow(s, 10); };
  for (int k = 0; k < 18; ++k) {
    x.push_back(kL * k / 17);
    y.push_back(p(x.back() / kL));
  }
  const auto fit = modal::fit_legendre(x, y, 10);
  for (double t = 0; t <= 1.0; t += 0.01) EXPECT_NEAR(fit(t * kL), p(t), 1e-9);
  EXPECT_THROW(modal::fit_legendre({0, 1}, {0, 1}, 10), std::invalid_argument);
}

// Beam modes sampled at 18 stations and compared with themselves: only the fit's truncation is
// left. A 10th-order fit of mode 4 (lambda = 11) misses about 2 J_11(lambda/2) ~ 0.4 % of its
// amplitude (Chebyshev tail of cos and cosh on [0, 1]); lower modes much less.
TEST(ShapeCompare, BeamAgainstItselfLeavesOnlyTheFitError) {
  for (double mu : {0.0, 0.73}) {
    const auto lam = modal::bending_roots(mu, 0.0, 4);
    for (int n = 0; n < 4; ++n) {
      const auto mode = modal::BeamMode::bending(lam[n], mu, 0.0, kL);
      std::vector<double> x, y;
      for (int k = 0; k < 18; ++k) {
        x.push_back(kL * k / 17);
        y.push_back(-3.0 * mode.evaluate(x.back())[0]);  // any scale and sign
      }
      const auto c = modal::compare_with_beam(std::to_string(n + 1) + "B", x, y, mode);
      EXPECT_LT(c.max_difference_percent, n < 3 ? 0.05 : 0.5) << "mode " << n + 1 << " mu " << mu;
      double peak = 0;
      for (double v : c.fit_values) peak = std::max(peak, std::abs(v));
      EXPECT_NEAR(peak, 1.0, 1e-12);
    }
  }
}

// The uniform strip (examples/strip): its FE modes are uniform-beam modes, so the comparison must
// report below 1 % for flap modes 1-4 (the acceptance value), and the beam frequencies
// with the spar's stiffness agree with the FE ones within the FE-vs-theory error of the strip
// (about 1 %, test_shell_models).
TEST(ShapeCompare, UniformStripMatchesBeamTheory) {
  const fem::Model model = plate_model(plate_mesh(60, 4, kL, kB), kSteel, kT, true, 10);
  const auto r = modal::run_modal(model);
  const auto idx = first_by_label(model, r);
  const auto ref = modal::beam_reference(model, r);
  EXPECT_NEAR(ref.structural_mass, kSteel.rho * kL * kB * kT, 1e-9);
  EXPECT_EQ(ref.tip_mass, 0.0);
  const auto k = modal::spar_beam({});
  for (const char* l : {"1B", "2B", "3B", "4B", "1C", "1T"}) {
    ASSERT_TRUE(idx.count(l)) << l;
    const auto c = modal::compare_mode(model, r, idx.at(l), l, k);
    EXPECT_EQ(c.x.size(), 18u);
    // Flap and chord: pure Euler-Bernoulli shapes. Torsion: the clamp's warping restraint acts in
    // a root zone of length ~ b = 2.8 % of L, so the twist shape may differ by about that much.
    EXPECT_LT(c.max_difference_percent, std::string(l) == "1T" ? 3.0 : 1.0) << l;
    EXPECT_NEAR(c.beam_frequency_hz / c.fe_frequency_hz, 1.0, 0.015) << l;
  }
}

// With the store of the reference data (M = 0.0417 kg, I_phi = 0.9753e-4 kg m^2 as two point masses
// on the tip): the beam reference reads M/(mL) and I_phi/(m K^2 L) from the model, and the FE
// modes follow eq. 2.6 (tip mass) and eq. 2.7 (tip inertia).
TEST(ShapeCompare, StripWithTipStoreMatchesBeamTheoryWithTipBody) {
  const double M = 0.0417, Iphi = 0.9753e-4;
  fem::Model model = plate_model(plate_mesh(60, 4, kL, kB), kSteel, kT, true, 10);
  add_store(model, M, Iphi);
  const auto r = modal::run_modal(model);
  const auto ref = modal::beam_reference(model, r);
  const double mL = kSteel.rho * kL * kB * kT;
  EXPECT_NEAR(ref.mass_ratio(), M / mL, 1e-9);
  EXPECT_NEAR(ref.tip_inertia_torsion, Iphi, 1e-12);
  // Mid-surface shell: the lumped masses carry rho b t b^2/12 (the t^2 part is rotary inertia).
  EXPECT_NEAR(ref.inertia_per_length, kSteel.rho * kB * kT * kB * kB / 12, 1e-3 * ref.inertia_per_length);
  const auto idx = first_by_label(model, r);
  const auto k = modal::spar_beam({});
  for (const char* l : {"1B", "2B", "3B", "4B", "1T"}) {
    ASSERT_TRUE(idx.count(l)) << l;
    const auto c = modal::compare_mode(model, r, idx.at(l), l, k);
    EXPECT_LT(c.max_difference_percent, std::string(l) == "1T" ? 3.0 : 1.0) << l;
    EXPECT_NEAR(c.beam_frequency_hz / c.fe_frequency_hz, 1.0, std::string(l) == "1T" ? 0.03 : 0.015) << l;
  }
}
