#include "parallel/sweep_ranks.hpp"

#include <mpi.h>
#include <petscsys.h>
#include <sched.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "fem/errors.hpp"
#include "parallel/mpi_session.hpp"

namespace halewing::parallel {
namespace {

struct Writer {
  std::vector<char> b;
  template <class T>
  void pod(const T& v) {
    const char* p = reinterpret_cast<const char*>(&v);
    b.insert(b.end(), p, p + sizeof(T));
  }
  void str(const std::string& s) {
    pod(std::uint64_t(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
  void vec(const std::vector<double>& v) {
    pod(std::uint64_t(v.size()));
    const char* p = reinterpret_cast<const char*>(v.data());
    b.insert(b.end(), p, p + v.size() * sizeof(double));
  }
  void fractions(const modal::EnergyFractions& f) {
    for (double x : {f.flap, f.lag, f.torsion, f.axial, f.other}) pod(x);
  }
};

struct Reader {
  const char*& at;
  const char* end;
  void need(size_t n) {
    if (size_t(end - at) < n) throw std::runtime_error("sweep: a truncated point record from another rank");
  }
  template <class T>
  T pod() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  std::string str() {
    const auto n = size_t(pod<std::uint64_t>());
    need(n);
    std::string s(at, n);
    at += n;
    return s;
  }
  std::vector<double> vec() {
    const auto n = size_t(pod<std::uint64_t>());
    need(n * sizeof(double));
    std::vector<double> v(n);
    std::memcpy(v.data(), at, n * sizeof(double));
    at += n * sizeof(double);
    return v;
  }
  modal::EnergyFractions fractions() {
    modal::EnergyFractions f;
    f.flap = pod<double>();
    f.lag = pod<double>();
    f.torsion = pod<double>();
    f.axial = pod<double>();
    f.other = pod<double>();
    return f;
  }
};

int affinity_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
  return std::max(1, CPU_COUNT(&set));
}

}  // namespace

std::vector<char> pack_point(const modal::SolvedPoint& p) {
  Writer w;
  w.pod(std::uint8_t(p.ok));
  w.str(p.message);
  w.vec(p.f);
  w.pod(p.seconds);
  w.pod(std::uint64_t(p.ids.size()));
  for (const auto& id : p.ids) {
    w.str(id.label);
    w.fractions(id.fractions);
    const modal::SpanwiseShape& s = id.shape;
    for (const auto* v : {&s.x, &s.u, &s.v, &s.w, &s.phi, &s.mass, &s.polar}) w.vec(*v);
    w.fractions(s.fractions);
  }
  return std::move(w.b);
}

modal::SolvedPoint unpack_point(const char*& at, const char* end) {
  Reader r{at, end};
  modal::SolvedPoint p;
  p.ok = r.pod<std::uint8_t>() != 0;
  p.message = r.str();
  p.f = r.vec();
  p.seconds = r.pod<double>();
  const auto n = size_t(r.pod<std::uint64_t>());
  for (size_t k = 0; k < n; ++k) {
    modal::ModeIdentity id;
    id.label = r.str();
    id.fractions = r.fractions();
    modal::SpanwiseShape& s = id.shape;
    for (auto* v : {&s.x, &s.u, &s.v, &s.w, &s.phi, &s.mass, &s.polar}) *v = r.vec();
    s.fractions = r.fractions();
    p.ids.push_back(std::move(id));
  }
  return p;
}

std::vector<modal::SolvedPoint> solve_points_over_ranks(const std::vector<modal::SweepSetting>& grid,
                                                        const modal::ModelBuilder& build,
                                                        modal::SweepSettings settings) {
  if (!started()) throw std::logic_error("solve_points_over_ranks: parallel::start() was not called");
  const int me = rank(), ranks = size();
  const MPI_Comm comm = PETSC_COMM_WORLD;
  const int total = int(grid.size());
  std::vector<modal::SweepSetting> mine;
  for (int i = me; i < total; i += ranks) mine.push_back(grid[i]);
  if (settings.jobs == 0) settings.jobs = affinity_cpus();
  std::vector<modal::SolvedPoint> solved;
  if (!mine.empty()) solved = modal::solve_points(mine, build, settings);

  // Gather: this rank's points, packed in its grid order, to rank 0.
  std::vector<char> bytes;
  for (const auto& p : solved) {
    const std::vector<char> one = pack_point(p);
    const std::uint64_t n = one.size();
    bytes.insert(bytes.end(), reinterpret_cast<const char*>(&n), reinterpret_cast<const char*>(&n) + sizeof n);
    bytes.insert(bytes.end(), one.begin(), one.end());
  }
  if (bytes.size() > size_t(std::numeric_limits<int>::max()))
    throw SolverError("sweep: one rank's results exceed 2 GB");
  int count = int(bytes.size());
  std::vector<int> counts(me == 0 ? ranks : 0), displs(me == 0 ? ranks : 0);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  std::vector<char> all;
  if (me == 0) {
    long sum = 0;
    for (int r = 0; r < ranks; ++r) {
      displs[r] = int(sum);
      sum += counts[r];
    }
    if (sum > long(std::numeric_limits<int>::max())) throw SolverError("sweep: the gathered results exceed 2 GB");
    all.resize(size_t(sum));
  }
  MPI_Gatherv(bytes.data(), count, MPI_CHAR, all.data(), counts.data(), displs.data(), MPI_CHAR, 0, comm);
  if (me != 0) return {};
  std::vector<modal::SolvedPoint> result(static_cast<size_t>(total));
  for (int r = 0; r < ranks; ++r) {
    const char* at = all.data() + displs[r];
    const char* end = at + counts[r];
    for (int i = r; i < total; i += ranks) {
      std::uint64_t n = 0;
      if (size_t(end - at) < sizeof n) throw SolverError("sweep: rank " + std::to_string(r) + " sent too few points");
      std::memcpy(&n, at, sizeof n);
      at += sizeof n;
      const char* stop = at + n;
      result[size_t(i)] = unpack_point(at, stop);
      at = stop;
    }
  }
  return result;
}

}  // namespace halewing::parallel
