// The assembly pieces (fem/assembly.hpp): the Assembler reproduces assemble(); its refill on a fixed
// topology equals a fresh assembly of the changed model; per-section contributions add up to K and
// M and follow the material constants as the theory says (K linear in E at fixed nu, M linear in
// rho), which is what the analytic sensitivities dK/dE = K_s / E, dM/drho = M_s / rho rest on; the
// section checks and material_problem give one message per broken rule.
#include <gtest/gtest.h>

#include <omp.h>

#include <Eigen/Dense>
#include <stdexcept>
#include <string>
#include <vector>

#include "fem/assembly.hpp"
#include "fem/errors.hpp"

using namespace halewing;
using namespace halewing::fem;
using Eigen::MatrixXd;
using Eigen::Vector3d;

namespace {

const Material kSteel{"steel", 200e9, 0.3, 7850.0};
const Material kAlu{"aluminium", 70e9, 0.33, 2700.0};

// Quad4 plate [0, 2] x [0, 0.5], nx x ny elements; sections "left" (x < 1, steel, 2 mm) and "right"
// (aluminium, 3 mm); clamped at x = 0 ("root"); a 0.1 kg point mass with inertia on the tip edge.
Model two_section_plate(int nx = 8, int ny = 2) {
  Model model;
  model.name = "two-sections";
  Mesh& m = model.mesh;
  m.source = "test";
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      m.nodes.emplace_back(2.0 * i / nx, 0.5 * j / ny, 0.0);
      m.node_tags.push_back(long(m.nodes.size()));
    }
  PhysicalGroup left{"left", 2, 1, {}, {}}, right{"right", 2, 2, {}, {}}, root{"root", 1, 3, {}, {}},
      tip{"tip", 1, 4, {}, {}};
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i;
      (2 * i < nx ? left : right).elements.push_back(int(m.elements.size()));
      m.elements.push_back({ElementType::Quad4, {a, a + 1, a + nx + 2, a + nx + 1}});
    }
  for (PhysicalGroup* g : {&left, &right}) {
    for (int e : g->elements)
      for (int n : m.elements[e].nodes) g->nodes.push_back(n);
    std::sort(g->nodes.begin(), g->nodes.end());
    g->nodes.erase(std::unique(g->nodes.begin(), g->nodes.end()), g->nodes.end());
  }
  for (int n = 0; n < int(m.nodes.size()); ++n) {
    if (m.nodes[n].x() == 0.0) root.nodes.push_back(n);
    if (m.nodes[n].x() == 2.0) tip.nodes.push_back(n);
  }
  m.groups = {left, right, root, tip};
  model.materials = {kSteel, kAlu};
  Section s;
  s.group = "left", s.kind = SectionKind::Shell, s.material = kSteel, s.thickness = 0.002;
  model.sections.push_back(s);
  s.group = "right", s.material = kAlu, s.thickness = 0.003;
  model.sections.push_back(s);
  Fix fix;
  fix.group = "root";
  model.fixes = {fix};
  PointMass pm;
  pm.position = Vector3d(2.05, 0.25, 0.0);
  pm.mass = 0.1;
  pm.inertia = Eigen::Vector3d(1e-4, 2e-4, 3e-4).asDiagonal();
  pm.attach = "tip";
  model.point_masses = {pm};
  return model;
}

MatrixXd dense(const Eigen::SparseMatrix<double>& A) { return MatrixXd(A); }

// Relative difference of two lower-triangular matrices (two assemblies that sum in another order
// differ by round-off, 1e-15 relative per entry).
double rel_diff(const Eigen::SparseMatrix<double>& A, const Eigen::SparseMatrix<double>& B) {
  return (dense(A) - dense(B)).norm() / dense(B).norm();
}

// The rigid-body mass block of a point mass at the reference node, mapped through T: with the
// reference node's DOFs r..r+5 independent, M_pm = T_r^T diag(m, m, m, I) T_r.
MatrixXd point_mass_block(const DofSystem& ds, const PointMass& pm, int ref) {
  MatrixXd Me = MatrixXd::Zero(6, 6);
  Me.topLeftCorner<3, 3>() = pm.mass * Eigen::Matrix3d::Identity();
  Me.bottomRightCorner<3, 3>() = pm.inertia;
  const MatrixXd T = MatrixXd(ds.T).middleRows(6 * (ds.num_mesh_nodes + ref), 6);
  const MatrixXd full = T.transpose() * Me * T;
  return MatrixXd(full.triangularView<Eigen::Lower>());
}

}  // namespace

TEST(Assembler, ReproducesAssembleAndItsMasses) {
  const Model model = two_section_plate();
  const AssembledSystem a = assemble(model);
  const Assembler assembler(model);
  const AssembledSystem b = assembler.assemble();
  EXPECT_EQ(a.dofs.num_reduced, b.dofs.num_reduced);
  EXPECT_EQ(a.K.nonZeros(), b.K.nonZeros());
  EXPECT_EQ(assembler.pattern().nonzeros(), a.K.nonZeros());
  EXPECT_LT(rel_diff(b.K, a.K), 1e-14);
  EXPECT_LT(rel_diff(b.M, a.M), 1e-14);
  // Masses: rho t A per section, plus the point mass.
  EXPECT_NEAR(a.group_mass[0], 7850.0 * 0.002 * 0.5, 1e-12);
  EXPECT_NEAR(a.group_mass[1], 2700.0 * 0.003 * 0.5, 1e-12);
  EXPECT_NEAR(a.total_mass, a.group_mass[0] + a.group_mass[1] + 0.1, 1e-14);
  EXPECT_DOUBLE_EQ(b.total_mass, a.total_mass);
}

// K = K_left + K_right, M = M_left + M_right + the point-mass block, each on the same pattern.
// The threads fill one colour of elements at a time (no two share a node or a reduced DOF, the tip
// edge's elements share the point mass's reference DOFs), so every entry sums in colour order:
// K, M and the nodal masses are the same bits on 1, 2 and 3 threads. (With one colour, i.e. the
// former dynamic schedule with atomic adds, 1 and 3 threads differ in the last bits.)
TEST(Assembler, ResultIsTheSameBitsOnAnyNumberOfThreads) {
  const Model model = two_section_plate(48, 12);
  const int threads_before = omp_get_max_threads();
  std::vector<AssembledSystem> runs;
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    runs.push_back(assemble(model));
  }
  omp_set_num_threads(threads_before);
  for (size_t r = 1; r < runs.size(); ++r) {
    SCOPED_TRACE("threads " + std::to_string(r + 1));
    ASSERT_EQ(runs[r].K.nonZeros(), runs[0].K.nonZeros());
    ASSERT_EQ(runs[r].M.nonZeros(), runs[0].M.nonZeros());
    long differ = 0;
    for (long q = 0; q < long(runs[0].K.nonZeros()); ++q) differ += runs[r].K.valuePtr()[q] != runs[0].K.valuePtr()[q];
    for (long q = 0; q < long(runs[0].M.nonZeros()); ++q) differ += runs[r].M.valuePtr()[q] != runs[0].M.valuePtr()[q];
    EXPECT_EQ(differ, 0);
    EXPECT_EQ(runs[r].node_mass, runs[0].node_mass);
    EXPECT_EQ(runs[r].total_mass, runs[0].total_mass);
  }
}

TEST(Assembler, SectionContributionsAddUpToTheSystem) {
  const Model model = two_section_plate();
  const Assembler assembler(model);
  const AssembledSystem sys = assembler.assemble();
  const SectionMatrices l = assembler.section_matrices(0), r = assembler.section_matrices(1);
  EXPECT_EQ(l.K.nonZeros(), sys.K.nonZeros());
  EXPECT_LT((dense(l.K) + dense(r.K) - dense(sys.K)).norm() / dense(sys.K).norm(), 1e-14);
  const MatrixXd pm = point_mass_block(sys.dofs, model.point_masses[0], 0);
  EXPECT_LT((dense(l.M) + dense(r.M) + pm - dense(sys.M)).norm() / dense(sys.M).norm(), 1e-14);
  EXPECT_NEAR(l.mass, sys.group_mass[0], 1e-15);
  EXPECT_NEAR(r.mass, sys.group_mass[1], 1e-15);
  // Sections do not overlap: the right half's K has no entries on DOFs only the left half touches
  // (the first free column belongs to the node next to the clamp, in the left half).
  EXPECT_EQ(dense(r.K).col(0).norm(), 0.0);
  EXPECT_GT(dense(l.K).col(0).norm(), 0.0);
}

// Isotropic K is linear in E at fixed nu and independent of rho; M is linear in rho and
// independent of E (Reissner-Mindlin: D = E t^3 / (12 (1 - nu^2)), membrane and shear ~ E t; mass
// rho t, rotary rho t^3 / 12): doubling E doubles K_s exactly, doubling rho doubles M_s. These are
// the derivatives the model updating uses: dK/dE = K_s / E, dM/drho = M_s / rho.
TEST(Assembler, SectionMatricesFollowTheMaterialLinearly) {
  const Model model = two_section_plate();
  const Assembler assembler(model);
  const SectionMatrices base = assembler.section_matrices(1);
  Section s = model.sections[1];
  s.material.E *= 2;
  const SectionMatrices stiffer = assembler.section_matrices(1, s);
  EXPECT_LT((dense(stiffer.K) - 2 * dense(base.K)).norm() / dense(base.K).norm(), 1e-14);
  EXPECT_LT((dense(stiffer.M) - dense(base.M)).norm() / dense(base.M).norm(), 1e-15);
  s = model.sections[1];
  s.material.rho *= 2;
  const SectionMatrices heavier = assembler.section_matrices(1, s);
  EXPECT_LT((dense(heavier.M) - 2 * dense(base.M)).norm() / dense(base.M).norm(), 1e-14);
  EXPECT_LT((dense(heavier.K) - dense(base.K)).norm() / dense(base.K).norm(), 1e-15);
  EXPECT_NEAR(heavier.mass, 2 * base.mass, 1e-15);
  // Per-section scales act the same way on the whole system.
  const AssembledSystem sys = assembler.assemble();
  const AssembledSystem scaled = assembler.assemble(SectionScales{{1.0, 2.0}, {1.0, 1.0}});
  EXPECT_LT((dense(scaled.K) - dense(sys.K) - dense(base.K)).norm() / dense(sys.K).norm(), 1e-14);
  EXPECT_LT(rel_diff(scaled.M, sys.M), 1e-15);
  s = model.sections[1];
  s.group = "left";
  EXPECT_THROW(assembler.section_matrices(1, s), std::invalid_argument);
}

// Refilling the fixed pattern for changed section data and point-mass values gives what a fresh
// assemble() of the changed model gives; a changed topology is refused.
TEST(Assembler, RefillOnAFixedTopologyEqualsAFreshAssembly) {
  const Model model = two_section_plate();
  const Assembler assembler(model);
  Model changed = model;
  changed.sections[0].material.E = 150e9;
  changed.sections[1].thickness = 0.004;
  changed.point_masses[0].mass = 0.3;
  const AssembledSystem refill = assembler.assemble(changed);
  const AssembledSystem fresh = assemble(changed);
  EXPECT_LT(rel_diff(refill.K, fresh.K), 1e-14);
  EXPECT_LT(rel_diff(refill.M, fresh.M), 1e-14);
  EXPECT_NEAR(refill.total_mass, fresh.total_mass, 1e-15);
  EXPECT_GT(rel_diff(refill.K, assembler.assemble().K), 1e-3);  // the change is seen
  Model moved = model;
  moved.point_masses[0].position.x() += 0.01;  // another rigid-link arm: another T
  EXPECT_THROW(assembler.assemble(moved), std::invalid_argument);
  Model other = model;
  other.fixes[0].dofs[5] = false;
  EXPECT_THROW(assembler.assemble(other), std::invalid_argument);
  Model bad = model;
  bad.sections[1].material.nu = 0.5;
  EXPECT_THROW(assembler.assemble(bad), InputError);
}

// One rule set: each broken rule gives its own message, at the section's source.
// A solid group with a 4-node tetrahedron among its tet10s is refused by name, not assembled without
// it: tet4 is not a "solid type" (it locks in bending), and the element loop used to skip every
// element that is neither shell nor solid before it reached the tet4 rule.
TEST(Assembler, ATet4InASolidSectionIsRefusedNotDropped) {
  Model model;
  Mesh& m = model.mesh;
  m.source = "test";
  for (const Vector3d& x : {Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(0, 0, 1),
                            Vector3d(0.5, 0, 0), Vector3d(0.5, 0.5, 0), Vector3d(0, 0.5, 0), Vector3d(0, 0, 0.5),
                            Vector3d(0, 0.5, 0.5), Vector3d(0.5, 0, 0.5), Vector3d(1, 1, 1)})
    m.nodes.push_back(x), m.node_tags.push_back(long(m.nodes.size()));
  m.elements.push_back({ElementType::Tet10, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}});
  m.elements.push_back({ElementType::Tet4, {1, 2, 3, 10}});
  m.groups = {PhysicalGroup{"body", 3, 1, {0, 1}, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}}};
  model.materials = {kSteel};
  Section s;
  s.group = "body", s.kind = SectionKind::Solid, s.material = kSteel, s.where = SourceRef{"model.toml", 7};
  model.sections = {s};
  try {
    element_sections(model);
    ADD_FAILURE() << "a tet4 element was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 7);
    EXPECT_NE(e.message().find("4-node tetrahedra"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("tet10"), std::string::npos) << e.message();
  }
}

TEST(Assembler, SectionChecksNameTheRuleBroken) {
  auto message = [](const Material& mat, SectionKind kind, double t) {
    Model model = two_section_plate(2, 1);
    model.sections[0].material = mat;
    model.sections[0].kind = kind;
    model.sections[0].thickness = t;
    model.sections[0].where = SourceRef{"model.toml", 12};
    try {
      element_sections(model);
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().line, 12);
      return e.message();
    }
    return std::string("no error");
  };
  Material m = kSteel;
  m.E = -1;
  EXPECT_EQ(message(m, SectionKind::Shell, 0.002), "material 'steel': E must be positive");
  m = kSteel, m.nu = 0.5;
  EXPECT_EQ(message(m, SectionKind::Shell, 0.002), "material 'steel': nu must lie in (-1, 0.5)");
  m = kSteel, m.rho = 0;
  EXPECT_EQ(message(m, SectionKind::Shell, 0.002), "material 'steel': rho must be positive");
  EXPECT_EQ(message(kSteel, SectionKind::Shell, 0.0), "section 'left': thickness must be positive");
  EXPECT_EQ(message(kSteel, SectionKind::Solid, 0.0),
            "section 'left' is a solid section but the group has quad4 elements (use kind = \"shell\")");
  const Material ortho = make_orthotropic("balsa", Orthotropic{1e9, 1e8, 1e8, 0.3, 0.3, 0.3, 1e7, 1e7, 1e7}, 150);
  EXPECT_NE(message(ortho, SectionKind::Shell, 0.002).find("orthotropic materials are for solid sections only"),
            std::string::npos);
  EXPECT_EQ(message(kSteel, SectionKind::Shell, 0.002), "no error");
  // The kernels' rule differs only in allowing a massless material.
  m = kSteel, m.rho = 0;
  EXPECT_FALSE(material_problem(m, DensityRule::ZeroAllowed));
  EXPECT_EQ(material_problem(m).key, "rho");
  m.rho = -1;
  EXPECT_EQ(material_problem(m, DensityRule::ZeroAllowed).message, "rho must not be negative");
  Orthotropic o{1e9, 1e8, 1e8, 0.3, 0.3, 0.3, 1e7, 1e7, 0.0};
  EXPECT_EQ(material_problem(make_orthotropic("balsa", o, 150)).message, "G_yz must be positive");
}
