// halewing sweep MODEL.toml --set KEY=LIST [--set ...] [--out DIR]: design curves. Reads the
// lists and the model, runs the sweep engine (modal/sweep.hpp: one modal solve per grid point in
// parallel, modes tracked by MAC along the first key) with a callback that builds each point's
// model from MODEL.toml, and writes sweep.json, sweep.csv and the f/f_ub plots (symbols at the
// points, natural cubic spline between them).
// halewing sweep-plot --curve NAME=DIR/sweep.json ... --mode 1B ...: overlays of several sweeps
// (the dissertation's combined-effect figures 2.7-2.10 and the 2-D/3-D ribs of figure 2.4).
#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "modal/blas_threads.hpp"
#include "app/command.hpp"
#include "io/atomic_file.hpp"
#include "io/design_output.hpp"  // write_sweep_contours: design maps of two-key sweeps
#include "io/format.hpp"
#include "io/model_input.hpp"
#include "io/param_range.hpp"
#include "io/plot.hpp"
#include "io/sweep_output.hpp"
#include "io/toml_util.hpp"
#include "io/value_list.hpp"
#include "io/wing_input.hpp"
#include "modal/sweep.hpp"
#ifdef HALEWING_WITH_PETSC
#include "parallel/mpi_session.hpp"
#include "parallel/sweep_ranks.hpp"
#endif

namespace {
using namespace halewing;
namespace fs = std::filesystem;

struct SweepArgs {
  std::string model;
  std::vector<std::string> sets;
  std::string out;
  int modes = 0;
  int jobs = 0;
  std::string title;
};

// An error without a line gets the line of the --set key in the model file.
InputError with_line(const InputError& e, const SourceRef& at) {
  if (e.where().line > 0) return e;
  return InputError(SourceRef{e.where().file.empty() ? at.file : e.where().file, at.line}, e.message());
}

std::string trim(std::string s) { return io::trimmed(std::move(s)); }

// --set KEY=LIST: the key must name a numeric model entry (an unknown one is an input error at the
// key's line, exit 2, before anything is written); LIST as io/value_list.hpp reads it.
modal::SweepAxis parse_set(const std::string& text, const std::string& file, const toml::table& root) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(file, 1, "--set " + text + ": expected KEY=LIST (LIST: v1,v2,... or start:step:stop)");
  modal::SweepAxis s;
  s.key = trim(text.substr(0, eq));
  const std::string list = trim(text.substr(eq + 1));
  const SourceRef at{file, io::override_line(root, s.key)};
  // Applied to a copy of the tree (InputError otherwise).
  try {
    toml::table copy = root;
    io::apply_override(copy, file, s.key, 0.0);
  } catch (const InputError& e) {
    throw with_line(e, at);
  }
  if (list.empty()) throw InputError(at, "--set " + text + ": the list of values is empty");
  s.values = io::parse_value_list(list, at.file, at.line, "--set " + text, io::ListDirection::Either);
  return s;
}

void progress(int done, int failed, int total) {
  const int w = 30, filled = total > 0 ? done * w / total : w;
  std::cerr << "\rsweep [" << std::string(filled, '#') << std::string(w - filled, '.') << "] " << done << "/" << total
            << " points";
  if (failed) std::cerr << " (" << failed << " failed)";
  if (done == total) std::cerr << "\n";
  std::cerr.flush();
}

// A design curve as the dissertation draws it: symbols at the computed points, a piecewise cubic
// spline between them; curve `index` gets its own colour, dash pattern and marker shape.
void add_curve(std::vector<io::Series>& series, const std::string& label, const std::vector<double>& x,
               const std::vector<double>& y, int index) {
  const bool spline = x.size() >= 2;
  series.push_back({label, x, y, false, true, index, 1 + index, index, spline});
  if (spline) {
    auto [sx, sy] = io::CubicSpline(x, y).sample(101);
    series.push_back({"", sx, sy, true, false, index, 1 + index});
  }
}

void write_figures(const fs::path& dir, const modal::SweepResult& r, const std::string& title) {
  // One figure per value of the second (and further) keys: f/f_ub against the first key.
  std::map<std::vector<double>, std::vector<const modal::SweepPoint*>> groups;
  for (const auto& p : r.points) {
    std::vector<double> rest;
    for (size_t k = 1; k < p.set.size(); ++k) rest.push_back(p.set[k].second);
    groups[rest].push_back(&p);
  }
  for (const auto& [rest, pts] : groups) {
    std::vector<io::Series> series;
    int color = 0;
    for (const auto& label : modal::core_labels()) {
      const size_t li =
          size_t(std::find(r.tracked_labels.begin(), r.tracked_labels.end(), label) - r.tracked_labels.begin());
      std::vector<double> x, y;
      for (const auto* p : pts)
        if (p->status == "ok" && li < p->modes.size() && p->modes[li].found() && p->modes[li].f_over_fub > 0) {
          x.push_back(p->set[0].second);
          y.push_back(p->modes[li].f_over_fub);
        }
      if (x.empty()) continue;
      add_curve(series, "f" + label, x, y, color++);
    }
    if (series.empty()) continue;
    std::string base = "f_over_fub";
    std::string t = title.empty() ? r.name : title;
    for (size_t k = 0; k < rest.size(); ++k) {
      base += "_" + r.keys[k + 1] + "=" + io::format_g(rest[k]);
      t += ", " + r.keys[k + 1] + " = " + io::format_g(rest[k]);
    }
    for (const char* ext : {".png", ".svg"}) io::write_line_plot(dir / (base + ext), t, r.keys[0], "f / f_ub", series);
  }
}

// Keys that the file does not hold (a [wing] default, say) are checked by reading the model once:
// an unknown key is an input error before anything is written; present keys were checked by
// parse_set.
void check_absent_keys(const std::string& file, const toml::table& root, const std::vector<modal::SweepAxis>& axes) {
  for (const auto& s : axes) {
    bool present = true;
    {
      const toml::table* t = &root;
      std::stringstream ss(s.key);
      std::string part;
      while (std::getline(ss, part, '.') && t) {
        const toml::node* n = t->get(part);
        if (!n) present = false;
        t = n ? n->as_table() : nullptr;
      }
    }
    if (present) continue;
    std::optional<InputError> first;
    bool any = false;
    for (double v : s.values) {
      try {
        (void)io::read_model(file, {{s.key, v}});
        any = true;
        break;
      } catch (const InputError& e) {
        if (!first) first = e;
      }
    }
    if (!any) throw with_line(*first, SourceRef{file, io::override_line(root, s.key)});
  }
}

int run_sweep(const SweepArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const toml::table root = io::parse_toml_file(a.model);
  std::vector<modal::SweepAxis> axes;
  for (const auto& s : a.sets) axes.push_back(parse_set(s, a.model, root));
  for (size_t i = 0; i < axes.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (axes[i].key == axes[j].key)
        throw InputError(a.model, io::override_line(root, axes[i].key), "--set " + axes[i].key + " is given twice");
  if (a.modes < 0) throw InputError(a.model, 1, "--modes must be at least 1");
  if (a.jobs < 0) throw InputError(a.model, 1, "--jobs must be at least 1");
  double points = 1;
  for (const auto& s : axes) points *= double(s.values.size());
  if (points > 10000) throw InputError(a.model, 1, "--set: more than 10000 points in the sweep");
  const std::vector<modal::SweepSetting> grid = modal::sweep_grid(axes);
  check_absent_keys(a.model, root, axes);

  modal::SweepResult res;
  res.model_file = a.model;
  res.name = io::get_string(root, a.model, "name", fs::path(a.model).stem().string());
  for (const auto& s : axes) res.keys.push_back(s.key);
  const io::BeamSpar spar = io::beam_spar(root, a.model);
  res.spar = spar.spar;
  res.spar_source = spar.source;
  res.f_ub = modal::uniform_beam_frequencies(spar.spar);
  const fs::path out = a.out.empty() ? fs::path("out") / (res.name + "-sweep") : fs::path(a.out);

  const int total = int(grid.size());
  modal::SweepSettings settings;
  settings.modes = a.modes;
  settings.jobs = a.jobs;
  settings.on_start = [&](int workers, int threads) {
    std::cerr << "halewing sweep: " << res.name << ": " << total << " points, " << workers << " parallel solves x "
              << threads << " threads\n";
    progress(0, 0, total);
    // The BLAS inside each factorization gets the same share (OpenBLAS's setting is process-wide).
    if (workers > 1) modal::set_blas_threads(threads);
  };
  settings.on_point = progress;
  const modal::ModelBuilder build = [&](const modal::SweepSetting& point) { return io::read_model(a.model, point); };
  std::vector<modal::SolvedPoint> solved;
#ifdef HALEWING_WITH_PETSC
  // Under mpirun the points are dealt out over the ranks (parallel/sweep_ranks.hpp); rank 0 reports
  // its own share's progress, tracks and writes.
  if (parallel::started() && parallel::size() > 1) {
    if (parallel::rank() != 0) {
      settings.on_start = [](int workers, int threads) {
        if (workers > 1) modal::set_blas_threads(threads);
      };
      settings.on_point = nullptr;
    } else {
      std::cerr << "halewing sweep: " << total << " points over " << parallel::size() << " MPI ranks\n";
    }
    solved = parallel::solve_points_over_ranks(grid, build, settings);
    if (parallel::rank() != 0) return 0;
  } else
#endif
    solved = modal::solve_points(grid, build, settings);
  modal::track_points(grid, int(axes[0].values.size()), solved, a.modes, res);
  int failed = 0;
  for (const auto& s : solved) failed += !s.ok;

  io::StagedDirectory stage(out);
  io::write_text_atomic(stage.path() / "sweep.json", io::sweep_json(res).dump(2) + "\n");
  io::write_text_atomic(stage.path() / "sweep.csv", io::sweep_csv(res));
  write_figures(stage.path(), res, a.title);
  {
    std::vector<std::string> skipped;
    io::write_sweep_contours(stage.path(), res, a.title, &skipped);
    for (const auto& s : skipped) std::cerr << "note: " << s << "\n";
  }
  stage.commit();

  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& n : res.notes) std::cerr << "  note: " << n << "\n";
  std::cout << "wrote " << (out / "sweep.json").string() << ", " << (out / "sweep.csv").string() << " and plots ("
            << total - failed << " of " << total << " points ok, " << secs << " s)\n";
  // Failed points are part of the result (status "failed"); only a sweep without any good point fails.
  return failed == total ? 3 : 0;
}

// --- sweep-plot -----------------------------------------------------------------------------------
struct PlotArgs {
  std::vector<std::string> curves;  // NAME=PATH
  std::vector<std::string> modes;
  std::string out;  // file base name (without extension)
  std::string title;
};

int run_sweep_plot(const PlotArgs& a) {
  if (a.curves.empty()) throw InputError("--curve", 0, "at least one --curve NAME=DIR/sweep.json");
  std::vector<io::Series> series;
  std::string xlabel;
  int color = 0;
  for (const auto& c : a.curves) {
    const auto eq = c.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError(c, 0, "--curve takes NAME=PATH");
    const std::string name = c.substr(0, eq);
    fs::path path = c.substr(eq + 1);
    if (fs::is_directory(path)) path /= "sweep.json";
    const modal::SweepResult r = io::read_sweep_json(path.string());
    if (r.keys.empty()) throw InputError(path.string(), 0, "the sweep has no keys");
    xlabel = r.keys[0];
    for (const auto& label : a.modes) {
      const auto it = std::find(r.tracked_labels.begin(), r.tracked_labels.end(), label);
      if (it == r.tracked_labels.end())
        throw InputError(path.string(), 0, "mode " + label + " is not tracked in this sweep");
      const size_t li = size_t(it - r.tracked_labels.begin());
      std::vector<double> x, y;
      for (const auto& p : r.points)
        if (p.status == "ok" && li < p.modes.size() && p.modes[li].found() && p.modes[li].f_over_fub > 0) {
          x.push_back(p.set[0].second);
          y.push_back(p.modes[li].f_over_fub);
        }
      if (x.empty()) continue;
      const std::string lab = a.modes.size() > 1 ? name + " f" + label : name;
      add_curve(series, lab, x, y, color++);
    }
  }
  const fs::path base = a.out.empty() ? fs::path("out/sweep-plot") : fs::path(a.out);
  if (!base.parent_path().empty()) fs::create_directories(base.parent_path());
  for (const char* ext : {".png", ".svg"})
    io::write_line_plot(fs::path(base.string() + ext), a.title, xlabel, "f / f_ub", series);
  std::cout << "wrote " << base.string() << ".png, .svg\n";
  return 0;
}

halewing::app::CommandRegistrar reg("sweep", [](CLI::App& parent) {
  auto args = std::make_shared<SweepArgs>();
  auto* cmd =
      parent.add_subcommand("sweep", "design curves: one modal solve per parameter value, modes tracked by MAC");
  cmd->add_option("model", args->model, "MODEL.toml")->required();
  cmd->add_option("--set", args->sets, "KEY=LIST, LIST = v1,v2,... or start:step:stop (repeat for a grid)")->required();
  cmd->add_option("--out", args->out, "output directory (default out/<name>-sweep)");
  cmd->add_option("--modes", args->modes, "modes per solve (default: [solver] modes)");
  cmd->add_option("--jobs", args->jobs, "parallel solves (default: all cores)");
  cmd->add_option("--title", args->title, "plot title (default: the model name)");
  cmd->callback([args] {
#ifdef HALEWING_WITH_PETSC
    // MPI only under an MPI launcher: the points are then spread over the ranks.
    if (halewing::parallel::launched_by_mpi()) halewing::parallel::start();
    halewing::app::set_exit_code(halewing::parallel::run_command([&] { return run_sweep(*args); }));
#else
    halewing::app::set_exit_code(run_sweep(*args));
#endif
  });
});

halewing::app::CommandRegistrar reg_plot("sweep-plot", [](CLI::App& parent) {
  auto args = std::make_shared<PlotArgs>();
  auto* cmd = parent.add_subcommand("sweep-plot", "overlay f/f_ub curves of several sweeps (PNG and SVG)");
  cmd->add_option("--curve", args->curves, "NAME=DIR or NAME=DIR/sweep.json (repeat)")->required();
  cmd->add_option("--mode", args->modes, "tracked label to draw, e.g. 1B (repeat)")->required();
  cmd->add_option("--out", args->out, "output file name without extension");
  cmd->add_option("--title", args->title, "plot title");
  cmd->callback([args] { halewing::app::set_exit_code(run_sweep_plot(*args)); });
});
}  // namespace
