// The Gmsh SDK reader: ASCII and binary MSH 4.1 give the same mesh; a damaged binary file is an
// InputError, not a crash of the process; reading leaves the OpenMP thread count as it was.
#include <gtest/gtest.h>
#include <omp.h>

#include "fem/errors.hpp"
#include "meshes/gmsh_io.hpp"

using namespace halewing;

namespace {
const std::string src = HALEWING_SOURCE_DIR;
}

TEST(GmshReader, AsciiAndBinaryAgree) {
  const fem::Mesh a = meshes::read_msh(src + "/examples/strip/strip.msh");
  const fem::Mesh b = meshes::read_msh(src + "/tests/meshes/data/strip_binary.msh");  // same .geo, -bin
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  ASSERT_EQ(a.elements.size(), b.elements.size());
  ASSERT_EQ(a.groups.size(), b.groups.size());
  // 60 x 4 quad8: 121 x 9 - 60 x 4 (no centre nodes) = 849 nodes; 240 quads + 4 + 60 edge lines.
  EXPECT_EQ(a.nodes.size(), 849u);
  for (const auto& g : a.groups) {
    const fem::PhysicalGroup* h = b.find_group(g.name);
    ASSERT_NE(h, nullptr) << g.name;
    EXPECT_EQ(g.nodes.size(), h->nodes.size()) << g.name;
    EXPECT_EQ(g.elements.size(), h->elements.size()) << g.name;
  }
  // ASCII MSH holds 16 significant digits: coordinates agree to rounding (|x| <= 0.45 m).
  for (size_t i = 0; i < a.nodes.size(); ++i) EXPECT_LT((a.nodes[i] - b.nodes[i]).norm(), 1e-15);
  const fem::PhysicalGroup* root = a.find_group("root");
  ASSERT_NE(root, nullptr);
  EXPECT_EQ(root->nodes.size(), 9u);  // 4 quad8 edges across the width
  for (int n : root->nodes) EXPECT_EQ(a.nodes[n].x(), 0.0);
}

// gmsh::initialize sets the OpenMP thread count to Gmsh's General.NumThreads (1): before
// GmshSession restored it, every OpenMP region after reading a mesh (assembly, the eigensolver's
// products) ran on one thread.
TEST(GmshReader, ReadingKeepsTheOpenMpThreadCount) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(3);
  (void)meshes::read_msh(src + "/examples/strip/strip.msh");
  EXPECT_EQ(omp_get_max_threads(), 3);
  omp_set_num_threads(before);
}

TEST(GmshReader, DamagedBinaryFileIsAnInputError) {
  // A fuzzed binary file on which Gmsh 4.8's reader segfaults (fuzz corpus).
  EXPECT_THROW(meshes::read_msh(src + "/fuzz/corpus/msh/crash-binary-gmsh-segv.msh"), InputError);
}
