// `mpirun -np 2 halewing sweep` (parallel/sweep_ranks.hpp) against the threaded sweep of the same
// grid: the same sweep.json - keys, points, statuses, tracked labels, each point's labels and
// frequencies, MAC - up to the run-to-run round-off of a solve. The strip's 1B eigenvalue is only
// defined to its round-off level, 4.6e-6 of lambda (eps |x|^T |K| |x|, see test_petsc_modes), i.e.
// 2.3e-6 of f: the threaded and the MPI runs sum the assembly in another thread order.
// Also: the byte form of a SolvedPoint survives the trip between ranks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/parallel/mpi_run.hpp"
#ifdef HALEWING_WITH_PETSC
#include "parallel/sweep_ranks.hpp"
#endif

namespace fs = std::filesystem;
using namespace halewing;

#ifdef HALEWING_WITH_PETSC
namespace {
nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}
// Equal up to `rel` on numbers, ignoring timings ("seconds").
void expect_close(const nlohmann::json& a, const nlohmann::json& b, double rel, const std::string& path) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    EXPECT_LE(std::abs(x - y), rel * std::max(std::abs(x), std::abs(y)) + 1e-12) << path << ": " << x << " vs " << y;
    return;
  }
  ASSERT_EQ(a.type(), b.type()) << path;
  if (a.is_object()) {
    ASSERT_EQ(a.size(), b.size()) << path;
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (it.key() == "seconds") continue;
      ASSERT_TRUE(b.contains(it.key())) << path << "." << it.key();
      expect_close(it.value(), b[it.key()], rel, path + "." + it.key());
    }
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << path;
    for (size_t i = 0; i < a.size(); ++i) expect_close(a[i], b[i], rel, path + "[" + std::to_string(i) + "]");
  } else {
    EXPECT_EQ(a, b) << path;
  }
}
}  // namespace

TEST(MpiSweep, TwoRanksWriteTheThreadedSweepJson) {
  const std::string strip = std::string(HALEWING_SOURCE_DIR) + "/examples/strip/strip.toml";
  const std::string set = " --set material.steel.E=180e9:10e9:220e9 --set section.strip.thickness=0.00127,0.0015";
  const fs::path threaded = test::scratch_path("sweep-threaded"), mpi = test::scratch_path("sweep-mpi");
  const auto a = test::run_halewing("sweep '" + strip + "'" + set + " --out '" + threaded.string() + "'");
  ASSERT_EQ(a.status, 0) << a.err;
  const auto b = test::run_mpi(2, "sweep '" + strip + "'" + set + " --out '" + mpi.string() + "'");
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(std::count(b.out.begin(), b.out.end(), '\n'), 1) << "written once: " << b.out;
  const auto ja = read_json(threaded / "sweep.json"), jb = read_json(mpi / "sweep.json");
  ASSERT_EQ(jb["points"].size(), 10u);
  expect_close(ja, jb, 2.5e-6, "sweep");
  EXPECT_TRUE(fs::exists(mpi / "sweep.csv"));
  fs::remove_all(threaded);
  fs::remove_all(mpi);
}

TEST(MpiSweep, BadKeyUnderMpirunIsOneErrorLine) {
  const std::string strip = std::string(HALEWING_SOURCE_DIR) + "/examples/strip/strip.toml";
  const fs::path out = test::scratch_path("sweep-bad");
  const auto r = test::run_mpi(2, "sweep '" + strip + "' --set nosuch.key=1,2 --out '" + out.string() + "'", 120);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(test::error_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("the model has no table [nosuch]"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(MpiSweep, PointRecordRoundTrip) {
  modal::SolvedPoint p;
  p.ok = true;
  p.message = "";
  p.f = {1.5, 2.5, 3.25};
  p.seconds = 0.125;
  modal::ModeIdentity id;
  id.label = "1T";
  id.fractions.torsion = 0.9;
  id.fractions.other = 0.1;
  id.shape.x = {0.1, 0.2};
  id.shape.phi = {1e-3, -2e-3};
  id.shape.polar = {7.0};
  id.shape.fractions.flap = 0.5;
  p.ids = {id, id};
  p.ids[1].label = "2B";
  const std::vector<char> bytes = parallel::pack_point(p);
  const char* at = bytes.data();
  const modal::SolvedPoint q = parallel::unpack_point(at, bytes.data() + bytes.size());
  EXPECT_EQ(at, bytes.data() + bytes.size());
  EXPECT_EQ(q.ok, p.ok);
  EXPECT_EQ(q.f, p.f);
  EXPECT_EQ(q.seconds, p.seconds);
  ASSERT_EQ(q.ids.size(), 2u);
  EXPECT_EQ(q.ids[1].label, "2B");
  EXPECT_EQ(q.ids[0].fractions.torsion, 0.9);
  EXPECT_EQ(q.ids[0].fractions.other, 0.1);
  EXPECT_EQ(q.ids[0].shape.x, id.shape.x);
  EXPECT_EQ(q.ids[0].shape.phi, id.shape.phi);
  EXPECT_EQ(q.ids[0].shape.polar, id.shape.polar);
  EXPECT_TRUE(q.ids[0].shape.u.empty());
  EXPECT_EQ(q.ids[0].shape.fractions.flap, 0.5);
  const char* short_at = bytes.data();
  EXPECT_THROW(parallel::unpack_point(short_at, bytes.data() + bytes.size() - 1), std::runtime_error);
}
#else
TEST(MpiSweep, NeedsPetsc) { GTEST_SKIP() << "built without PETSc (HALEWING_WITH_PETSC off)"; }
#endif
