// `--backend petsc` and `[solver] backend = "petsc"` on a halewing built without PETSc
// (HALEWING_WITH_PETSC off): one `error: FILE[:LINE]: ... built without PETSc ...` line, exit 2,
// nothing written. Compiled in both configurations; with PETSc it checks instead that the
// message path is not taken (the backend runs).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/parallel/mpi_run.hpp"

namespace fs = std::filesystem;
using namespace halewing;

namespace {
const std::string kStrip = std::string(HALEWING_SOURCE_DIR) + "/examples/strip/strip.toml";

// The strip with `[solver] backend = "petsc"` (line 25) in a scratch directory.
fs::path strip_with_backend_key(const std::string& name) {
  const fs::path dir = test::scratch_path(name);
  fs::create_directories(dir);
  fs::copy_file(std::string(HALEWING_SOURCE_DIR) + "/examples/strip/strip.msh", dir / "strip.msh");
  std::ifstream in(kStrip);
  std::stringstream text;
  text << in.rdbuf() << "backend = \"petsc\"\n";
  std::ofstream(dir / "strip.toml") << text.str();
  return dir;
}
}  // namespace

TEST(BackendAvailability, PetscRequestedOnThisBuild) {
  const fs::path out = test::scratch_path("backend-out");
  const fs::path dir = strip_with_backend_key("backend-key");
  const auto opt = test::run_halewing("modes '" + kStrip + "' --backend petsc --out '" + out.string() + "'");
  const bool without = opt.err.find("built without PETSc") != std::string::npos;
#ifdef HALEWING_WITH_PETSC
  EXPECT_FALSE(without) << opt.err;
  EXPECT_EQ(opt.status, 0) << opt.err;
#else
  EXPECT_TRUE(without) << opt.err;
  EXPECT_EQ(opt.status, 2);
  EXPECT_EQ(test::error_lines(opt.err), 1) << opt.err;
  EXPECT_EQ(opt.err.rfind("error: " + kStrip + ": backend petsc: this halewing was built without PETSc", 0), 0u)
      << opt.err;
  EXPECT_FALSE(fs::exists(out));
  const auto key = test::run_halewing("modes '" + (dir / "strip.toml").string() + "' --out '" + out.string() + "'");
  EXPECT_EQ(key.status, 2);
  EXPECT_EQ(test::error_lines(key.err), 1) << key.err;
  EXPECT_NE(key.err.find("strip.toml:25: backend petsc: this halewing was built without PETSc"), std::string::npos)
      << key.err;
  EXPECT_FALSE(fs::exists(out));
#endif
  fs::remove_all(out);
  fs::remove_all(dir);
}
