#pragma once
// `mpirun -np N halewing sweep ...` (docs/parallel.md): the sweep's grid points dealt out over the
// ranks round-robin (point i to rank i mod N), each rank solving its points with the serial engine
// (modal::solve_points: each point a serial CHOLMOD solve), the SolvedPoints gathered to rank 0 in
// grid order; rank 0 then tracks and writes exactly what the threaded run writes.
#include <vector>

#include "modal/sweep.hpp"

namespace halewing::parallel {

// Collective over PETSC_COMM_WORLD (parallel::start() first). Every rank passes the same grid.
// settings.jobs = 0 becomes the CPUs this rank may run on (its affinity mask: 1 when mpirun binds
// each rank to a core). Returns on rank 0 every point's result in grid order; on the other ranks an
// empty vector. settings.on_point is called with this rank's own counts.
std::vector<modal::SolvedPoint> solve_points_over_ranks(const std::vector<modal::SweepSetting>& grid,
                                                        const modal::ModelBuilder& build,
                                                        modal::SweepSettings settings);

// The byte form in which a SolvedPoint travels between ranks (exposed for its round-trip test).
std::vector<char> pack_point(const modal::SolvedPoint& p);
modal::SolvedPoint unpack_point(const char*& at, const char* end);

}  // namespace halewing::parallel
