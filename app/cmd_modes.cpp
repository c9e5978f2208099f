// halewing modes MODEL.toml [--modes N] [--out DIR] [--backend cholmod|petsc]: natural frequencies
// and mode shapes. The backend is --backend, else [solver] backend, else "cholmod" (serial CHOLMOD +
// Spectra, modal/modal_analysis.hpp). "petsc" (parallel/petsc_modes.hpp, docs/parallel.md) runs on
// every rank of `mpirun -np N halewing modes ...`; rank 0 alone writes the same outputs.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "modal/blas_threads.hpp"
#include "app/command.hpp"
#include "io/atomic_file.hpp"
#include "io/model_input.hpp"
#include "io/modes_output.hpp"
#include "io/toml_util.hpp"
#include "io/vtk_output.hpp"
#include "modal/mode_labels.hpp"
#ifdef HALEWING_WITH_PETSC
#include "parallel/mpi_session.hpp"
#include "parallel/petsc_modes.hpp"
#endif

namespace {
struct ModesArgs {
  std::string model;
  int modes = 0;
  std::string out;
  std::string backend;  // empty: [solver] backend, else cholmod
};

// --backend, else [solver] backend (checked by io::read_model), else "cholmod"; the SourceRef says
// where the choice was made, for the "built without PETSc" error.
std::string choose_backend(const ModesArgs& a, halewing::SourceRef& where) {
  using namespace halewing;
  where = SourceRef{a.model, 0};
  if (!a.backend.empty()) {
    if (a.backend != "cholmod" && a.backend != "petsc")
      throw InputError(a.model, 0, "--backend " + a.backend + ": expected cholmod or petsc");
    return a.backend;
  }
  const toml::table root = io::parse_toml_file(a.model);
  const toml::table* solver = root["solver"].as_table();
  if (!solver || !solver->get("backend")) return "cholmod";
  where.line = int(solver->get("backend")->source().begin.line);
  return io::get_string(*solver, a.model, "backend", "cholmod");
}

int run_modes(const ModesArgs& a) {
  using namespace halewing;
  const auto t0 = std::chrono::steady_clock::now();
  SourceRef backend_at;
#ifdef HALEWING_WITH_PETSC
  // Each phase that can fail on some ranks only is agreed (parallel::collective_phase): one error
  // line from rank 0, the same exit status everywhere, no rank left waiting.
  using parallel::collective_phase;
  const bool mpi = parallel::started();
  const int rank = parallel::rank();
  const int ranks = parallel::size();
#else
  auto collective_phase = [](auto&& f) { return f(); };
  const bool mpi = false;
  const int rank = 0, ranks = 1;
#endif
  const std::string backend = collective_phase([&] { return choose_backend(a, backend_at); });
#ifndef HALEWING_WITH_PETSC
  if (backend == "petsc")
    throw InputError(backend_at,
                     "backend petsc: this halewing was built without PETSc (install petsc-dev and "
                     "slepc-dev, scripts/deps, and configure with -DHALEWING_WITH_PETSC=ON)");
#endif
  fem::Model model = collective_phase([&] { return io::read_model(a.model); });
  if (a.modes < 0 || (a.modes == 0 && model.solver.modes < 1))
    throw InputError(a.model, 0, "--modes must be at least 1");
  const double mesh_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::filesystem::path out =
      a.out.empty() ? std::filesystem::path("out") / model.name : std::filesystem::path(a.out);
  if (rank == 0)
    std::cerr << "halewing modes: " << model.name << ": " << model.mesh.nodes.size() << " nodes, "
              << model.mesh.elements.size() << " elements\n";
  modal::ModalResult r;
  nlohmann::json backend_json;
  if (backend == "petsc") {
#ifdef HALEWING_WITH_PETSC
    parallel::start();  // a run without mpirun: one rank (MPI singleton)
    // Ranks sharing a node share its cores: MUMPS's BLAS (OpenBLAS's threads) and the OpenMP
    // assembly get their share each, as the sweep's parallel solves do, unless the environment
    // says otherwise (OMP_NUM_THREADS, OPENBLAS_NUM_THREADS).
    if (const int local = parallel::ranks_on_this_node(); local > 1) {
      const int share = std::max(1, int(std::thread::hardware_concurrency()) / local);
      if (!std::getenv("OPENBLAS_NUM_THREADS")) modal::set_blas_threads(share);
      if (!std::getenv("OMP_NUM_THREADS")) omp_set_num_threads(share);
    }
    parallel::PetscSolveInfo info;
    r = parallel::run_modal_petsc(model, a.modes, &info);
    backend_json = {{"name", "petsc"},
                    {"ranks", info.ranks},
                    {"partition", info.partition},
                    {"rows_per_rank", info.rows_per_rank},
                    {"kernels_per_rank", info.kernels_per_rank},
                    {"off_rank_columns_per_rank", info.ghosts_per_rank},
                    {"matrix_nonzeros", info.matrix_nonzeros},
                    {"mass_matrix_nonzeros", info.mass_nonzeros},
                    {"krylov_schur_restarts", info.restarts},
                    {"converged", info.converged},
                    {"modes_recovered", info.modes_recovered},
                    {"mumps_factor_entries", info.factor_entries},
                    {"mumps_factor_mb_max", info.factor_mb_max},
                    {"mumps_factor_mb_total", info.factor_mb_total},
                    {"mumps_ordering", info.ordering},
                    {"rss_mb_by_phase_per_rank", info.rss_mb_by_phase},
                    {"peak_rss_mb_per_rank", info.peak_rss_mb}};
    if (rank != 0) return 0;
    std::cerr << "  petsc backend, " << info.ranks << (info.ranks == 1 ? " rank" : " ranks")
              << "; peak memory per rank";
    for (double m : info.peak_rss_mb) std::cerr << " " << int(m + 0.5) << " MB";
    std::cerr << "\n";
#endif
  } else {
    if (mpi && ranks > 1)
      throw InputError(backend_at,
                       "the cholmod backend runs in one process: run it without mpirun, or choose "
                       "--backend petsc");
    r = modal::run_modal(model, a.modes);
  }
  std::cerr << "  " << r.system.dofs.num_reduced << " DOFs; assembly " << r.assembly_seconds << " s, factorization "
            << r.factorization_seconds << " s, eigensolve " << r.eigensolve_seconds << " s\n";
  const auto ids = modal::identify_modes(model.mesh, r);
  io::StagedDirectory stage(out);
  nlohmann::json j = io::modes_json(model, r, ids, mesh_s);
  if (!backend_json.is_null()) j["backend"] = backend_json;
  io::write_text_atomic(stage.path() / "modes.json", j.dump(2) + "\n");
  io::write_modes_vtk(stage.path(), model, r);
  stage.commit();
  for (size_t k = 0; k < r.frequencies_hz.size(); ++k)
    std::cout << "mode " << k + 1 << ": " << r.frequencies_hz[k] << " Hz  " << ids[k].label << "\n";
  std::cout << "wrote " << (out / "modes.json").string() << ", " << (out / "modes.pvd").string() << "\n";
  return 0;
}

int run_modes_command(const ModesArgs& a) {
#ifdef HALEWING_WITH_PETSC
  // MPI only when an MPI launcher started the process (or, later, for --backend petsc): serial runs
  // never pay MPI_Init.
  if (halewing::parallel::launched_by_mpi()) halewing::parallel::start();
  return halewing::parallel::run_command([&] { return run_modes(a); });
#else
  return run_modes(a);
#endif
}

halewing::app::CommandRegistrar reg("modes", [](CLI::App& parent) {
  auto args = std::make_shared<ModesArgs>();
  auto* cmd = parent.add_subcommand("modes", "natural frequencies and mode shapes of a model");
  cmd->add_option("model", args->model, "MODEL.toml")->required();
  cmd->add_option("--modes", args->modes, "number of modes (default: [solver] modes)");
  cmd->add_option("--out", args->out, "output directory (default out/<name>)");
  cmd->add_option("--backend", args->backend,
                  "modal solver: cholmod (serial, default) or petsc (PETSc/SLEPc/MUMPS under MPI; default: [solver] "
                  "backend)");
  cmd->callback([args] { halewing::app::set_exit_code(run_modes_command(*args)); });
});
}  // namespace
