#pragma once
// Assembly of the reduced stiffness and mass matrices of a Model, in the four steps of deal.II's
// DoFHandler / SparsityPattern / AffineConstraints and Ikarus' assembler split:
//
// 1. Section checks (element_sections): sections give each structural element its kernel
//    (fem/element.hpp); every section's material, thickness, group and element kinds are checked.
// 2. DOF map (build_dof_system): a node carries rotations only if a shell or a reference point uses
//    it (solid-only nodes have 3 active DOFs). Point masses and rigid links add reference nodes
//    (6 DOFs) after the mesh nodes; linked nodes become dependent DOFs (fem/constraints.hpp), ties
//    add constraints from fem/tie.hpp. Fixed and dependent DOFs are eliminated:
//    u_full = T u_reduced with T built once. No unit diagonals are left behind.
// 3. Sparsity pattern (SparsityPattern), built once from the element blocks: the lower triangle
//    (column-major), the form CHOLMOD and Spectra's SparseSymMatProd<double, Lower> take.
// 4. Assembler: element kernels (and the point masses, one more kernel: a 6x6 rigid-body mass) are
//    scattered straight into the reduced space, K_r += T_e^T K_e T_e, on that pattern.
//
// `assemble(model)` does all four once. A solver that changes only section properties or point-mass
// values (a sweep over E, rho, thickness, store mass; a model-updating iteration) builds one
// Assembler and refills the values on its fixed topology with Assembler::assemble(changed_model).
//
// Sensitivities (model updating, analytic eigenvalue derivatives d lambda/dp = phi^T (dK/dp -
// lambda dM/dp) phi for mass-normalised phi): Assembler::section_matrices(s) gives K_s and M_s, the
// contribution of section s alone, on the same pattern and reduced DOFs as the full K and M, so
//   dK/dE_s   = K_s / E_s          (isotropic: K is linear in E at fixed nu; M does not depend on E)
//   dM/drho_s = M_s / rho_s        (K does not depend on rho)
//   thickness or nu (nonlinear): central difference of section_matrices(s, section with t +- h).
// Point masses are not part of any section's contribution (their dM/dm is the 6x6 rigid-body block).
#include <Eigen/Sparse>
#include <vector>

#include "fem/constraints.hpp"
#include "fem/model.hpp"

namespace halewing::fem {

struct DofSystem {
  int num_mesh_nodes = 0;
  int num_nodes = 0;                               // mesh nodes + reference nodes
  std::vector<Eigen::Vector3d> reference_nodes;    // positions of the reference nodes
  std::vector<unsigned char> active;               // per full DOF: carries stiffness or mass
  std::vector<unsigned char> fixed;                // per full DOF: fixed by a [[fix]]
  Eigen::SparseMatrix<double, Eigen::RowMajor> T;  // (6 num_nodes) x num_reduced
  int num_reduced = 0;

  // u_full (6 num_nodes) from a reduced vector.
  Eigen::VectorXd expand(const Eigen::VectorXd& reduced) const { return T * reduced; }
};

struct AssembledSystem {
  Eigen::SparseMatrix<double> K;  // lower triangle, num_reduced x num_reduced
  Eigen::SparseMatrix<double> M;  // lower triangle
  DofSystem dofs;
  double total_mass = 0.0;            // kg, elements + point masses
  std::vector<double> group_mass;     // per section, kg (same order as Model::sections)
  std::vector<double> node_mass;      // lumped translational mass per node (row sums), mesh + reference nodes
  std::vector<double> node_rotary_x;  // point-mass rotary inertia about the span axis per node (kg m^2)
  double assembly_seconds = 0.0;
};

// Throws InputError (with the TOML source of the offending item) for unknown groups, element kinds
// that do not fit their section, empty attach groups, invalid material data.
AssembledSystem assemble(const Model& model);

// Nodes of a group, checked: InputError at `where` if the group is missing or has no nodes.
const PhysicalGroup& require_group(const Mesh& mesh, const std::string& name, const SourceRef& where, const char* what);

// --- 1. Section checks ------------------------------------------------------------------------

// The material and thickness rules of one section (InputError at section.where): a valid material,
// isotropic for shells, thickness > 0 for shells. The same messages for assembly and the CalculiX
// export.
void check_section(const Section& section);

// Section index of every element (-1: no section; lower-dimensional elements only select nodes),
// after check_section and the mesh checks of every section: the group exists, its elements fit
// the section kind (no tet4), no element has two sections, the group has shell or solid elements.
std::vector<int> element_sections(const Model& model);

// --- 2. DOF map ---------------------------------------------------------------------------------

// Active DOFs, reference nodes, constraints (rigid links, point-mass attachments, ties), fixes, and
// T: full -> reduced. `element_section` from element_sections(model).
DofSystem build_dof_system(const Model& model, const std::vector<int>& element_section);

// --- 3. Sparsity pattern ------------------------------------------------------------------------

// Every element with a section, and every reference node, is a block: the sorted reduced DOFs that
// its full DOFs map to through T. The pattern is the lower triangle of the union of the blocks'
// dense couplings.
class SparsityPattern {
 public:
  SparsityPattern() = default;
  SparsityPattern(const Model& model, const std::vector<int>& element_section, const DofSystem& dofs);

  // The pattern as a num_reduced x num_reduced lower-triangular matrix of zeros.
  const Eigen::SparseMatrix<double>& zero_matrix() const { return pattern_; }
  long nonzeros() const { return long(pattern_.nonZeros()); }

  int num_blocks() const { return int(block_start_.size()) - 1; }
  int element_block(int element) const { return element_block_[element]; }  // -1: no section
  int reference_block(int reference_node) const { return num_blocks() - num_reference_ + reference_node; }
  const int* block_dofs(int block) const { return block_dofs_.data() + block_start_[block]; }
  int block_size(int block) const { return int(block_start_[block + 1] - block_start_[block]); }

 private:
  friend AssembledSystem assemble(const Model& model);
  std::vector<long> block_start_{0};  // block b: block_dofs_[block_start_[b] .. block_start_[b + 1])
  std::vector<int> block_dofs_;
  std::vector<int> element_block_;
  int num_reference_ = 0;
  Eigen::SparseMatrix<double> pattern_;
};

// --- 4. Assembler -------------------------------------------------------------------------------

// Per-section factors on the element matrices: K = sum_s stiffness[s] K_s, M = sum_s mass[s] M_s
// + point masses. Empty: every factor 1.
struct SectionScales {
  std::vector<double> stiffness;
  std::vector<double> mass;
};

// One section's contribution (no point masses), on the full pattern and the reduced DOFs.
struct SectionMatrices {
  Eigen::SparseMatrix<double> K;  // lower triangle
  Eigen::SparseMatrix<double> M;  // lower triangle
  double mass = 0.0;              // kg
};

// Steps 1-3 once for a model; values then as often as needed. Keeps a reference to the model,
// which must outlive the Assembler.
class Assembler {
 public:
  explicit Assembler(const Model& model);

  const Model& model() const { return model_; }
  const std::vector<int>& element_section() const { return element_section_; }
  const DofSystem& dofs() const { return dofs_; }
  const SparsityPattern& pattern() const { return pattern_; }

  // The assembled system of the model (what assemble(model) returns), optionally with per-section
  // factors on K and M.
  AssembledSystem assemble(const SectionScales& scales = {}) const;

  // The same for `changed`, a model with this one's topology: the same mesh, section groups and
  // kinds, fixes, rigid links, ties, point-mass positions and attachments; only section materials
  // and thicknesses and point-mass masses and inertias may differ. Refills the values on the fixed
  // pattern. Throws std::invalid_argument if the topology differs, InputError for invalid data.
  AssembledSystem assemble(const Model& changed, const SectionScales& scales = {}) const;

  // K_s and M_s of section s alone (see the header comment for dK/dp, dM/dp), with the section's
  // own properties, or with `properties` in their place (same group and kind; e.g. another E, rho
  // or thickness for a finite difference).
  SectionMatrices section_matrices(int s) const;
  SectionMatrices section_matrices(int s, const Section& properties) const;

 private:
  friend AssembledSystem assemble(const Model& model);
  struct Fill;
  void fill(const Fill& f, Eigen::SparseMatrix<double>& K, Eigen::SparseMatrix<double>& M, AssembledSystem* sys) const;

  const Model& model_;
  std::vector<int> element_section_;
  DofSystem dofs_;
  SparsityPattern pattern_;
  // Elements grouped by colour: no two elements of one colour share a mesh node or a reduced DOF,
  // so the threads fill one colour at a time without atomics, and every entry of K and M sums its
  // element contributions in colour order: the same bits whatever the thread count.
  std::vector<long> color_start_{0};  // colour c: colored_elements_[color_start_[c] .. color_start_[c + 1])
  std::vector<long> colored_elements_;
};

}  // namespace halewing::fem
