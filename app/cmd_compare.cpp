// halewing compare MODEL.toml [--out DIR]: FE mode shapes against uniform-beam theory
// (dissertation section 2.2.6, figures 2.11-2.16) and, for a [wing] model, Table 2.1
// (FE frequencies at d_N = 0.5 with and without store and mass correction beside the
// dissertation's and the measured values). Writes compare.json, one figure per mode and variant
// (PNG + SVG), report.html (self-contained) and report.md. The engines: io::beam_spar (the spar
// behind the beam stiffness, as sweep's f_ub), io::build_wing_variant (store on/off, d_N, mass
// target) and modal::compare_with_beam_theory (solve, label, compare).
// Speed (issue #20): every model is built first (the wing's mesh once: meshes/wing_mesh_cache), a
// Table 2.1 column that is one of the variants (same store, d_N and mass target) takes the variant's
// solve, solves of one sparsity pattern (store on or off) share their symbolic factorization, and
// the solves run --jobs at a time (modal::solve_comparisons; each with its share of the cores).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "modal/blas_threads.hpp"
#include "app/command.hpp"
#include "io/atomic_file.hpp"
#include "io/format.hpp"
#include "io/model_input.hpp"
#include "io/plot.hpp"
#include "io/report.hpp"
#include "io/toml_util.hpp"
#include "io/wing_hook.hpp"
#include "io/wing_input.hpp"
#include "meshes/wing_params.hpp"
#include "modal/mode_labels.hpp"
#include "modal/shape_compare.hpp"
#include "modal/sweep.hpp"

namespace {
using namespace halewing;
namespace fs = std::filesystem;
using nlohmann::json;

struct CompareArgs {
  std::string model;
  std::string out;
  int modes = 0;
  double experiment_mass_per_length = 0.2351;  // kg/m, Tang & Dowell 2001 (mass-correction target)
  bool no_table = false;
  int jobs = 1;  // parallel solves (0: one per core); 1 keeps the serial rounding
};

const std::vector<std::string> kLabels = {"1B", "2B", "3B", "4B", "1C", "1T"};

std::string fmt(double v, int prec = 4) { return std::isfinite(v) ? io::format_g(v, prec) : "-"; }

struct Variant {
  std::string name;  // "as given", "with store", "without store"
  std::string tag;   // file-name part
  fem::Model model;
  bool store = false;  // [wing] variants: the build_wing_variant arguments
  double step_depth = 0, mass = 0;
};

// What Table 2.1 keeps of a solve.
struct ColumnSolve {
  std::map<std::string, double> f;  // lowest mode of each label, Hz
  double total_mass = 0;
};
ColumnSolve column_solve(const modal::LabelledModes& s) {
  ColumnSolve c;
  for (const char* l : {"1B", "2B", "1C", "1T"})
    if (s.first.count(l)) c.f[l] = s.result.frequencies_hz[s.first.at(l)];
  c.total_mass = s.result.system.total_mass;
  return c;
}

fem::Model wing_variant(const toml::table& root, const std::string& file, bool store, double dN, double total_mass,
                        int solver_modes) {
  fem::Model m = io::build_wing_variant(root, file, store, dN, total_mass);
  m.solver.modes = solver_modes;
  return m;
}

void plot_comparison(const fs::path& base, const modal::ModeComparison& c, const std::string& variant) {
  std::vector<io::Series> s;
  s.push_back({"FE data (18 stations)", c.x, c.fe, false, true, 0});
  s.push_back({"FE least-squares fit (order 10)", c.grid, c.fit_values, true, false, 0});
  s.push_back({"uniform beam theory", c.grid, c.beam_values, true, false, 1, 3});
  const std::string sym = c.component == 'w' ? "chi" : c.component == 'v' ? "psi" : "Theta";
  const std::string title = c.label + " (" + variant + "), max difference " + fmt(c.max_difference_percent, 3) + " %";
  // Second panel: fit - beam in % of the beam shape's maximum (the title's number, made visible).
  double bmax = 0;
  for (double b : c.beam_values) bmax = std::max(bmax, std::abs(b));
  io::Series d{"", c.grid, {}, true, false, 0};
  for (size_t i = 0; i < c.grid.size() && i < c.fit_values.size() && i < c.beam_values.size(); ++i)
    d.y.push_back(bmax > 0 ? 100 * (c.fit_values[i] - c.beam_values[i]) / bmax : 0.0);
  d.x.resize(d.y.size());
  for (const char* ext : {".png", ".svg"})
    io::write_panel_plot(fs::path(base.string() + ext), title, "x [m]",
                         {{sym + "(x), normalised", s, 2.5}, {"fit - beam [% of max]", {d}, 1, false}});
}

int run_compare(const CompareArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  fem::Model base = io::read_model(a.model);
  const int modes = a.modes > 0 ? a.modes : std::max(base.solver.modes, 12);
  toml::table root = io::parse_toml_file(a.model);
  const bool is_wing = root.contains("wing");
  std::string toml_text;
  {
    std::ifstream in(a.model);
    std::ostringstream s;
    s << in.rdbuf();
    toml_text = s.str();
  }
  const fs::path out = a.out.empty() ? fs::path("out") / (base.name + "-compare") : fs::path(a.out);

  std::vector<std::string> assumptions;
  meshes::WingParams wp;
  if (is_wing) {
    wp = io::read_wing(root, a.model);
    assumptions = meshes::wing_assumptions(wp);
  }
  const modal::BeamStiffness stiffness = modal::spar_beam(io::beam_spar(root, a.model).spar);
  assumptions.push_back(
      "beam-theory frequencies use the stiffness of the un-notched spar alone (EI_flap = " + fmt(stiffness.EI_flap) +
      " N m^2, EI_lag = " + fmt(stiffness.EI_lag) + " N m^2, GJ = " + fmt(stiffness.GJ) +
      " N m^2) with the FE model's own m and m K^2; shapes do not depend on it");
  assumptions.push_back(
      "the FE shape is the rigid cross-section motion fitted at each station, evaluated on the "
      "mid-chord line y = (y_min + y_max)/2 of the mesh");

  // Variants: the model as given; a [wing] with the store also gets its store-less twin (and vice versa).
  std::vector<Variant> variants;
  if (is_wing) {
    const double dN = wp.step_depth;
    variants.push_back({"with store", "with_store", wing_variant(root, a.model, true, dN, wp.total_mass, modes), true,
                        dN, wp.total_mass});
    variants.push_back({"without store", "without_store", wing_variant(root, a.model, false, dN, wp.total_mass, modes),
                        false, dN, wp.total_mass});
  } else {
    variants.push_back({base.point_masses.empty() ? "as given" : "with point masses", "model", base});
  }

  // Table 2.1's columns at d_N = 0.5: a column equal to a variant takes its solve, the others get
  // their own model (built here, before any solve, so that a bad input fails first).
  struct Col {
    std::string name;
    bool store;
    double mass;
    int variant = -1;  // the variant with these build arguments, or -1
    int task = -1;     // else: its solve among the tasks
  };
  std::vector<Col> cols;
  std::vector<fem::Model> column_models;
  const bool table = is_wing && !a.no_table;
  if (table) {
    const double mexp = a.experiment_mass_per_length * wp.span;
    cols = {{"w/o store", false, 0.0},
            {"w/ store", true, 0.0},
            {"w/o store, mass corrected", false, mexp},
            {"w/ store, mass corrected", true, mexp + wp.store_mass}};
    for (auto& c : cols) {
      for (size_t v = 0; v < variants.size(); ++v)
        if (variants[v].store == c.store && variants[v].step_depth == 0.5 && variants[v].mass == c.mass)
          c.variant = int(v);
      if (c.variant < 0) {
        c.task = int(variants.size() + column_models.size());
        column_models.push_back(wing_variant(root, a.model, c.store, 0.5, c.mass, modes));
      }
    }
  }

  // The solves (modal::solve_comparisons): variants compared with beam theory, then the remaining
  // columns, --jobs at a time; pattern group 1 with the store, 0 without.
  std::vector<modal::ComparisonTask> tasks;
  for (const auto& v : variants) tasks.push_back({&v.model, true, v.store ? 1 : 0});
  for (size_t k = 0; k < column_models.size(); ++k) {
    bool store = false;
    for (const auto& c : cols)
      if (c.task == int(variants.size() + k)) store = c.store;
    tasks.push_back({&column_models[k], false, store ? 1 : 0});
  }
  modal::ComparisonCallbacks progress;
  progress.on_task = [&](int i) {
    if (i < int(variants.size()))
      std::cerr << "halewing compare: " << base.name << " (" << variants[i].name
                << "): " << variants[i].model.mesh.nodes.size() << " nodes\n";
    for (const auto& c : cols)
      if (c.task == i) std::cerr << "halewing compare: Table 2.1, " << c.name << "\n";
  };
  progress.on_workers = [](int workers, int threads) {
    // The BLAS inside each factorization gets the same share (OpenBLAS's setting is process-wide).
    if (workers > 1) modal::set_blas_threads(threads);
  };
  const std::vector<modal::BeamTheoryComparison> solved =
      modal::solve_comparisons(tasks, modes, stiffness, kLabels, a.jobs, progress);

  io::StagedDirectory stage(out);
  json j;
  j["name"] = base.name;
  j["model"] = a.model;
  j["stations"] = 18;
  j["fit_order"] = 10;
  j["normalisation"] = "unit maximum deflection of fit and beam mode; difference = max |fit - beam| / max |beam|";
  json jmodes = json::array(), jvariants = json::array();
  io::Report rep;
  rep.title = "halewing compare: " + base.name;
  io::ReportSection summary{"Mode shapes against uniform-beam theory"};
  summary.paragraphs.push_back(
      "FE modal deflections at 18 spanwise stations on the mid-chord line, a least-squares polynomial of order 10 "
      "through them, and the uniform cantilever beam mode of the same kind and order with the FE model's own tip "
      "ratios M/(mL), J/(mL^3) and m K^2 L / I_phi (dissertation eqs 2.5-2.7). Both shapes are normalised to a unit "
      "maximum; the difference is the largest deviation of the fit from the beam mode over the span.");
  std::vector<io::ReportSection> figure_sections;
  // Dissertation values (section 2.2.6): without store, flap modes 2-4 differ by 5.38, 9.72, 13.5 %.
  const std::map<std::string, double> diss_without = {{"2B", 5.38}, {"3B", 9.72}, {"4B", 13.5}};

  for (size_t vi = 0; vi < variants.size(); ++vi) {
    const Variant& v = variants[vi];
    const modal::BeamTheoryComparison& cmp = solved[vi];
    const modal::LabelledModes& s = cmp.solved;
    const modal::BeamReference& ref = cmp.reference;
    json jv;
    jv["variant"] = v.name;
    jv["mass_kg"] = s.result.system.total_mass;
    jv["M_over_mL"] = ref.mass_ratio();
    jv["mLK2_over_Iphi"] = ref.tip_inertia_torsion > 0 ? json(1.0 / ref.torsion_inertia_ratio()) : json(nullptr);
    jv["frequencies_hz"] = s.result.frequencies_hz;
    json labels = json::array();
    for (const auto& id : s.ids) labels.push_back(id.label);
    jv["labels"] = labels;
    io::ReportTable t{
        "Variant: " + v.name + " (M/mL = " + fmt(ref.mass_ratio()) + ", mLK^2/I_phi = " +
            (ref.tip_inertia_torsion > 0 ? fmt(1.0 / ref.torsion_inertia_ratio()) : std::string("inf")) + ")",
        {"mode", "FE f [Hz]", "beam f [Hz] (spar stiffness)", "max difference [%]", "dissertation (without store) [%]"},
        {}};
    io::ReportSection figs{"Figures: " + v.name};
    json jvm = json::array();
    for (const auto& lc : cmp.labels) {
      const std::string& label = lc.label;
      if (lc.mode < 0) {
        jv["missing"].push_back(label);
        t.rows.push_back({label, "not found in " + std::to_string(modes) + " modes", "", "", ""});
        continue;
      }
      const modal::ModeComparison& c = lc.comparison;
      const fs::path fig = stage.path() / (v.tag + "_" + label);
      plot_comparison(fig, c, v.name);
      json jm = {{"label", c.label},
                 {"variant", v.name},
                 {"mode_index", lc.mode + 1},
                 {"frequency_hz", c.fe_frequency_hz},
                 {"beam_frequency_hz", c.beam_frequency_hz},
                 {"max_difference_percent", c.max_difference_percent},
                 {"component", c.component == 'w'   ? "w"
                               : c.component == 'v' ? "v"
                                                    : "phi"},
                 {"stations_x_m", c.x},
                 {"fe_normalised", c.fe},
                 {"fit_coefficients", c.fit.coef},
                 {"beam_root", modal::beam_mode_for(label, ref).root()},
                 {"figure", fig.filename().string() + ".png"}};
      jmodes.push_back(jm);
      jvm.push_back(jm);
      const auto d = diss_without.find(label);
      t.rows.push_back({label, fmt(c.fe_frequency_hz), fmt(c.beam_frequency_hz), fmt(c.max_difference_percent, 3),
                        d != diss_without.end() ? fmt(d->second, 3) : ""});
      figs.figures.push_back(
          {c.label + " (" + v.name + ")", fs::path(fig.string() + ".png"), fs::path(fig.string() + ".svg")});
    }
    jv["modes"] = jvm;
    jvariants.push_back(jv);
    summary.tables.push_back(t);
    figure_sections.push_back(figs);
  }
  j["modes"] = jmodes;
  j["variants"] = jvariants;
  rep.sections.push_back(summary);

  // Table 2.1.
  if (table) {
    std::vector<std::map<std::string, double>> f(cols.size());
    json jt = json::array();
    for (size_t c = 0; c < cols.size(); ++c) {
      const ColumnSolve s = cols[c].variant >= 0 ? column_solve(solved[cols[c].variant].solved)
                                                 : column_solve(solved[cols[c].task].solved);
      f[c] = s.f;
      jt.push_back({{"column", cols[c].name},
                    {"store", cols[c].store},
                    {"total_mass_target_kg", cols[c].mass > 0 ? json(cols[c].mass) : json(nullptr)},
                    {"mass_kg", s.total_mass},
                    {"frequencies_hz", f[c]}});
    }
    // Dissertation Table 2.1, mass-corrected ANSYS values; measured with store (Tang & Dowell figure,
    // digitised; 2B not given). Uncorrected ANSYS and measured without store were lost in the text.
    const std::map<std::string, double> d_wo = {{"1B", 3.968}, {"2B", 24.83}, {"1C", 22.29}, {"1T", 140.9}};
    const std::map<std::string, double> d_w = {{"1B", 2.658}, {"2B", 19.87}, {"1C", 14.93}, {"1T", 25.71}};
    const std::map<std::string, double> meas = {{"1B", 2.55}, {"1C", 13.8}, {"1T", 26.2}};
    io::ReportTable t{
        "Table 2.1: natural frequencies [Hz] at d_N = 0.5",
        {"mode", "FE w/o store", "FE w/ store", "FE w/o store (mass corr.)", "FE w/ store (mass corr.)",
         "dissertation w/o store (mass corr.)", "dissertation w/ store (mass corr.)", "measured w/ store"},
        {}};
    auto get = [](const std::map<std::string, double>& m, const char* k) {
      auto it = m.find(k);
      return it == m.end() ? std::string("-") : fmt(it->second);
    };
    for (const char* l : {"1B", "2B", "1C", "1T"})
      t.rows.push_back(
          {l, get(f[0], l), get(f[1], l), get(f[2], l), get(f[3], l), get(d_wo, l), get(d_w, l), get(meas, l)});
    j["table_2_1"] = {
        {"step_depth", 0.5},
        {"fe", jt},
        {"dissertation_mass_corrected_hz", {{"without_store", d_wo}, {"with_store", d_w}}},
        {"measured_with_store_hz", meas},
        {"mass_correction_target", "assumed: m L with m = " + fmt(a.experiment_mass_per_length) +
                                       " kg/m (Tang & Dowell 2001 beam data), plus the store mass with the store"}};
    io::ReportSection s21{"Table 2.1"};
    s21.tables.push_back(t);
    s21.bullets.push_back(
        "Mass correction: all densities scaled by one factor so that the total mass is m L (+ M), m = " +
        fmt(a.experiment_mass_per_length) +
        " kg/m (assumed: the published beam mass per length; the "
        "experiment's total mass is not in the sources).");
    s21.bullets.push_back(
        "Measured values with store are digitised from a Tang & Dowell figure (public); measured "
        "values without store and the uncorrected dissertation values were lost in the text.");
    rep.sections.push_back(s21);
  }
  for (auto& fsn : figure_sections) rep.sections.push_back(fsn);
  io::ReportSection inputs{"Inputs and assumptions"};
  inputs.paragraphs.push_back("Model file: " + a.model + "; modes computed per solve: " + std::to_string(modes) + ".");
  inputs.bullets = assumptions;
  inputs.preformatted = toml_text;
  rep.sections.push_back(inputs);
  j["assumptions"] = assumptions;

  io::write_text_atomic(stage.path() / "compare.json", j.dump(2) + "\n");
  io::write_text_atomic(stage.path() / "report.html", io::report_html(rep));
  io::write_text_atomic(stage.path() / "report.md", io::report_markdown(rep, stage.path()));
  stage.commit();
  for (const auto& m : jmodes)
    std::cout << m["variant"].get<std::string>() << " " << m["label"].get<std::string>() << ": FE "
              << m["frequency_hz"].get<double>() << " Hz, beam " << m["beam_frequency_hz"].get<double>()
              << " Hz, max difference " << m["max_difference_percent"].get<double>() << " %\n";
  std::cout << "wrote " << (out / "compare.json").string() << ", report.html, report.md ("
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s)\n";
  return 0;
}

halewing::app::CommandRegistrar reg("compare", [](CLI::App& parent) {
  auto args = std::make_shared<CompareArgs>();
  auto* cmd = parent.add_subcommand("compare", "FE mode shapes against uniform-beam theory; Table 2.1 for a wing");
  cmd->add_option("model", args->model, "MODEL.toml")->required();
  cmd->add_option("--out", args->out, "output directory (default out/<name>-compare)");
  cmd->add_option("--modes", args->modes, "modes per solve (default: max([solver] modes, 12))");
  cmd->add_option("--experiment-mass-per-length", args->experiment_mass_per_length,
                  "mass-correction target m in kg/m (default 0.2351, Tang & Dowell)");
  cmd->add_flag("--no-table", args->no_table, "skip the Table 2.1 solves of a wing model");
  cmd->add_option("--jobs", args->jobs, "parallel solves (default 1: the serial order and rounding; 0: one per core)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args] { halewing::app::set_exit_code(run_compare(*args)); });
});
}  // namespace
