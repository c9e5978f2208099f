// `halewing lco` by harmonic balance; interface in lco_harmonic_balance.hpp, docs/lco.md.
#include "app/lco_harmonic_balance.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <optional>
#include <sstream>

#include "aeroelastic/beam_wing.hpp"
#include "aeroelastic/continuation.hpp"
#include "aeroelastic/fe_wing.hpp"
#include "aeroelastic/flutter.hpp"
#include "aeroelastic/harmonic_balance.hpp"
#include "aeroelastic/lco_systems.hpp"
#include "aeroelastic/nonlinear_wing.hpp"
#include "fem/errors.hpp"
#include "io/atomic_file.hpp"
#include "io/plot.hpp"
#include "modal/modal_basis.hpp"

namespace halewing::app {
namespace {
namespace ae = halewing::aeroelastic;
using nlohmann::json;
constexpr double kPi = std::numbers::pi;

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}
}  // namespace

int run_lco_harmonic_balance(const io::AeroInput& in, const std::string& input, const std::string& out_opt,
                             bool quiet) {
  const auto& L = in.lco;
  const std::vector<double> speeds = L.speeds.empty() ? in.speeds : L.speeds;
  if (speeds.size() < 2)
    throw InputError(
        input, L.method_line,
        "lco.method = \"harmonic-balance\" needs at least two speeds (the Hopf point is searched between them)");
  const ae::NonlinearOptions no = io::nonlinear_options(L);
  std::optional<ae::NonlinearWing> wing;
  std::optional<ae::FeWing> fe;
  ae::BeamWing beam_wing;
  ae::LinearAeroelasticSystem lin;
  ae::HbSettings hs;
  ae::ContinuationSettings cs;
  try {
    io::LcoStructure st = io::read_lco_structure(in);
    fe = std::move(st.fe);
    beam_wing = st.wing;
    wing.emplace(st.basis, beam_wing, in.strips, in.aero, L.static_lift, no);
    lin = ae::build_beam_wing(st.basis, beam_wing, in.strips, 0.0);
    hs.harmonics = L.harmonics;
    hs.time_samples = L.hb_time_samples;
    hs.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(input, L.method_line, e.what());
  }
  ae::WingSystem ws(*wing);
  cs.parameter_min = speeds.front();
  cs.parameter_max = speeds.back();
  cs.output = ws.midspan_output();
  cs.amplitude_reference = L.amplitude_reference_mm * 1e-3;
  cs.parameter_reference = L.speed_reference;
  cs.ds_min = L.ds_min;
  cs.ds_max = L.ds_max;
  cs.ds_initial = std::clamp(0.1, L.ds_min, L.ds_max);
  cs.max_points = L.max_points;
  cs.floquet_steps = L.floquet_steps;
  cs.stability = L.stability == "floquet" ? ae::StabilityMethod::Floquet
                 : L.stability == "hill"  ? ae::StabilityMethod::Hill
                 : L.stability == "both"  ? ae::StabilityMethod::Both
                                          : ae::StabilityMethod::None;
  if (!quiet) cs.progress = [](const std::string& s) { std::cerr << s << std::endl; };
  const auto fl = ae::analyse_flutter(lin, in.aero, speeds);
  const ae::HopfPoint hopf = ae::locate_hopf(ws, speeds);
  if (!hopf.found) throw SolverError("lco (harmonic balance): no Hopf point of the equilibrium: " + hopf.reason);
  ae::HarmonicBalance hb(ws, hs);
  const ae::Branch br = ae::continue_limit_cycles(hb, hopf, cs);
  if (br.points.empty()) throw SolverError("lco (harmonic balance): no limit cycle found: " + br.end_reason);

  json j;
  j["name"] = in.name;
  j["input"] = in.file.string();
  j["method"] = "harmonic-balance";
  j["aero_model"] = ae::aero_kind_name(in.aero.kind);
  j["structure"] = fe ? "fe-model" : "beam-wing";
  j["harmonics"] = hb.harmonics();
  j["time_samples"] = hb.samples();
  j["stability_method"] = L.stability;
  j["root_angle_deg"] = in.aero.root_angle * 180.0 / kPi;
  j["switches"] = {{"structural_nonlinearity", no.structural_nonlinearity},
                   {"stall_nonlinearity", no.stall_nonlinearity},
                   {"stall_r_squared", no.stall_r_squared},
                   {"structural_quartic", no.structural_quartic},
                   {"gravity", no.gravity},
                   {"drag", no.drag},
                   {"geometric_twist", no.geometric_twist}};
  j["linear_flutter_speed_m_s"] = fl.flutter_speed ? json(*fl.flutter_speed) : json(nullptr);
  j["hopf"] = {{"speed_m_s", hopf.parameter}, {"frequency_hz", hopf.omega / (2 * kPi)}};
  json folds = json::array();
  for (int i : br.folds) {
    const auto& p = br.points[i];
    folds.push_back(
        {{"speed_m_s", p.parameter}, {"midspan_rms_mm", p.output_rms * 1e3}, {"frequency_hz", p.omega / (2 * kPi)}});
  }
  j["folds"] = folds;
  j["points"] = br.points.size();
  j["end_reason"] = br.end_reason;
  // Floquet's check (docs/lco.md): steps doubled from floquet_steps until |mu_trivial - 1| <=
  // floquet_tolerance; the points still above it have no trustworthy stability.
  const bool floquet = cs.stability == ae::StabilityMethod::Floquet || cs.stability == ae::StabilityMethod::Both;
  if (floquet) {
    j["floquet_tolerance"] = cs.floquet_tolerance;
    j["floquet_max_steps"] = cs.floquet_max_steps;
    j["floquet_unreliable_points"] = br.floquet_unreliable;
    json unreliable = json::array();
    for (const auto& p : br.points)
      if (!p.floquet_reliable) unreliable.push_back(p.parameter);
    j["floquet_unreliable_speeds_m_s"] = unreliable;
    j["floquet_steps_total"] = br.floquet_steps_total;
  }
  j["stability_wall_s"] = br.stability_wall_s;
  j["jacobians"] = br.jacobians;
  j["residual_evaluations"] = br.residuals;
  j["wall_s"] = br.wall_s;

  const std::filesystem::path dir =
      out_opt.empty() ? std::filesystem::path("out") / in.name : std::filesystem::path(out_opt);
  io::StagedDirectory stage(dir);
  io::write_file_atomic(stage.path() / "bifurcation.csv", [&](std::ostream& os) {
    // branch: the direction of the branch in U at the point (up: U increases along the arclength);
    // at a located fold, where dU/ds = 0 and its computed sign is round-off, the direction of the
    // segment that ends there.
    os << "branch,speed_m_s,midspan_rms_mm,status,stable,harmonics,frequency_hz,midspan_mean_mm,midspan_peak_mm,fold,"
          "floquet_max_modulus,hill_max_real,floquet_trivial_error,floquet_steps,floquet_reliable\n";
    bool up = true;
    for (const auto& p : br.points) {
      if (!p.fold) up = p.tangent_parameter >= 0;
      os << (up ? "up" : "down") << "," << num(p.parameter) << "," << num(p.output_rms * 1e3)
         << ",lco," << (p.stability_known ? (p.stable ? "true" : "false") : "") << "," << hb.harmonics() << ","
         << num(p.omega / (2 * kPi)) << "," << num(p.output_mean * 1e3) << "," << num(p.output_peak * 1e3) << ","
         << (p.fold ? 1 : 0) << "," << num(p.floquet_max_modulus) << "," << num(p.hill_max_real) << ","
         << num(p.floquet_trivial_error) << "," << (floquet ? std::to_string(p.floquet_steps) : "") << ","
         << (floquet ? (p.floquet_reliable ? "1" : "0") : "") << "\n";
    }
  });
  // Figure: stable parts solid, unstable dashed, folds and the Hopf point marked.
  std::vector<io::Series> series;
  bool have_stable = false, have_unstable = false;
  for (size_t i = 0; i < br.points.size();) {
    const bool st = br.points[i].stable;
    io::Series s;
    s.color = st ? 0 : 1;
    s.style = st ? 1 : 2;
    if ((st && !have_stable) || (!st && !have_unstable)) s.label = st ? "stable cycles" : "unstable cycles";
    (st ? have_stable : have_unstable) = true;
    size_t k = i;
    if (i > 0) {  // join to the previous segment
      s.x.push_back(br.points[i - 1].parameter);
      s.y.push_back(br.points[i - 1].output_rms * 1e3);
    }
    for (; k < br.points.size() && br.points[k].stable == st; ++k) {
      s.x.push_back(br.points[k].parameter);
      s.y.push_back(br.points[k].output_rms * 1e3);
    }
    series.push_back(s);
    i = k;
  }
  io::Series hopf_mark, fold_mark;
  hopf_mark.label = "Hopf " + num(std::round(hopf.parameter * 1000) / 1000) + " m/s";
  hopf_mark.line = false;
  hopf_mark.marker = true;
  hopf_mark.color = 2;
  hopf_mark.x = {hopf.parameter};
  hopf_mark.y = {0.0};
  series.push_back(hopf_mark);
  if (!br.folds.empty()) {
    fold_mark.label = "fold";
    fold_mark.line = false;
    fold_mark.marker = true;
    fold_mark.color = 3;
    for (int i : br.folds) {
      fold_mark.x.push_back(br.points[i].parameter);
      fold_mark.y.push_back(br.points[i].output_rms * 1e3);
    }
    series.push_back(fold_mark);
  }
  io::PlotOptions marks;
  if (fl.flutter_speed)
    marks.markers.push_back({*fl.flutter_speed, "linear flutter " + num(*fl.flutter_speed) + " m/s"});
  for (const char* ext : {".png", ".svg"})
    io::write_line_plot(stage.path() / (std::string("bifurcation") + ext),
                        "Bifurcation (harmonic balance, N = " + std::to_string(hb.harmonics()) + "): " + in.name,
                        "flow velocity U [m/s]", "mid-span rms amplitude [mm]", series, marks);
  io::write_text_atomic(stage.path() / "lco.json", j.dump(2) + "\n");
  stage.commit();
  std::cout << in.name << ": harmonic balance N = " << hb.harmonics() << ", Hopf " << hopf.parameter << " m/s";
  for (int i : br.folds) std::cout << ", fold " << br.points[i].parameter << " m/s";
  std::cout << "; " << br.points.size() << " cycles in " << br.wall_s << " s (" << br.end_reason << ")";
  if (floquet && br.floquet_unreliable > 0)
    std::cout << "; " << br.floquet_unreliable << " cycles with |mu_trivial - 1| above " << cs.floquet_tolerance
              << " (stability not trustworthy there, see floquet_reliable)";
  std::cout << " -> " << dir.string() << "\n";
  return 0;
}

}  // namespace halewing::app
