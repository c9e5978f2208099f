#include "fem/assembly.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <stdexcept>

#include "fem/element.hpp"
#include "fem/huge_pages.hpp"
#include "fem/tie.hpp"

namespace halewing::fem {
namespace {

using RowMajorT = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// Full DOFs of an element in its kernel's row order.
void element_dofs(const Element& el, std::vector<int>& dofs) {
  dofs.clear();
  const int per = is_shell_type(el.type) ? 6 : 3;
  for (int n : el.nodes)
    for (int d = 0; d < per; ++d) dofs.push_back(6 * n + d);
}

void reference_dofs(int node, std::vector<int>& dofs) {
  dofs.clear();
  for (int d = 0; d < 6; ++d) dofs.push_back(6 * node + d);
}

// Scratch space of one thread's scatter.
struct ScatterWork {
  std::vector<std::pair<int, double>> terms;  // per full DOF of the block: T entries as (local index, w)
  std::vector<int> term_start;
  Eigen::MatrixXd Kr, Mr;
};

// Each element matrix is first reduced densely, Kr = T_e^T K_e T_e over the block's sorted
// reduced DOFs (no atomics, no searches), then its lower triangle goes to the global values
// through one merge of each block column with the pattern column. Ke and Me are multiplied by
// k_scale and m_scale.
void scatter(const SparsityPattern& pattern, const RowMajorT& T, int block, const std::vector<int>& full,
             const Eigen::MatrixXd& Ke, const Eigen::MatrixXd& Me, double k_scale, double m_scale,
             Eigen::SparseMatrix<double>& K, Eigen::SparseMatrix<double>& M, ScatterWork& w) {
  const int* red = pattern.block_dofs(block);
  const int nr = pattern.block_size(block);
  if (nr == 0) return;
  const int n = int(full.size());
  w.terms.clear();
  w.term_start.assign(n + 1, 0);
  for (int a = 0; a < n; ++a) {
    for (RowMajorT::InnerIterator it(T, full[a]); it; ++it)
      w.terms.push_back({int(std::lower_bound(red, red + nr, int(it.col())) - red), it.value()});
    w.term_start[a + 1] = int(w.terms.size());
  }
  w.Kr.setZero(nr, nr);
  w.Mr.setZero(nr, nr);
  for (int b = 0; b < n; ++b)
    for (int tb = w.term_start[b]; tb < w.term_start[b + 1]; ++tb) {
      const auto [jb, wb] = w.terms[tb];
      for (int a = 0; a < n; ++a) {
        const double k = k_scale * Ke(a, b), m = m_scale * Me(a, b);
        if (k == 0.0 && m == 0.0) continue;
        for (int ta = w.term_start[a]; ta < w.term_start[a + 1]; ++ta) {
          const auto [ia, wa] = w.terms[ta];
          const double ww = wa * wb;
          w.Kr(ia, jb) += ww * k;
          w.Mr(ia, jb) += ww * m;
        }
      }
    }
  const int* outer = K.outerIndexPtr();
  const int* inner = K.innerIndexPtr();
  double* kv = K.valuePtr();
  double* mv = M.valuePtr();
  for (int b = 0; b < nr; ++b) {
    const int j = red[b];
    // Rows red[b..nr) are sorted and all present in column j: one forward walk finds them.
    const int* p = inner + outer[j];
    const int* pe = inner + outer[j + 1];
    for (int a = b; a < nr; ++a) {
      p = std::lower_bound(p, pe, red[a]);
      const long q = p - inner;
      const double k = w.Kr(a, b), m = w.Mr(a, b);
      // No other thread writes this entry now: the elements of one colour share no reduced DOF.
      if (k != 0.0) kv[q] += k;
      if (m != 0.0) mv[q] += m;
    }
  }
}

double scale_of(const std::vector<double>& v, int s) { return v.empty() ? 1.0 : v[s]; }

// M is filled on K's pattern (one pattern, one scatter) and then loses its exact zeros: a solid's
// consistent mass couples only DOFs of the same direction, so two thirds of K's entries are zero in
// M (solid strip of issue #20: 19.9 M entries in K's lower triangle; M keeps 3 of a node pair's 9
// and 3 of a node's 6, about 6.7 M), and the
// eigensolver reads M in every Krylov step. Removing exact zeros changes no sum: each product
// and the shifted matrix K - sigma M have the same values to the last bit.
void drop_exact_zeros(Eigen::SparseMatrix<double>& A) {
  A.prune([](Eigen::Index, Eigen::Index, const double& v) { return v != 0.0; });
  Eigen::SparseMatrix<double> packed;  // squeeze() would copy into arrays not advised for huge pages
  copy_with_huge_pages(A, packed);
  A.swap(packed);
}

}  // namespace

const PhysicalGroup& require_group(const Mesh& mesh, const std::string& name, const SourceRef& where,
                                   const char* what) {
  const PhysicalGroup* g = mesh.find_group(name);
  if (!g) {
    std::string known;
    for (const auto& gg : mesh.groups) known += (known.empty() ? "" : ", ") + gg.name;
    throw InputError(where,
                     std::string(what) + ": physical group '" + name + "' is not in the mesh (groups: " + known + ")");
  }
  if (g->nodes.empty()) throw InputError(where, std::string(what) + ": physical group '" + name + "' has no nodes");
  return *g;
}

// --- 1. Section checks --------------------------------------------------------------------------

void check_section(const Section& s) {
  const Material& m = s.material;
  if (m.orthotropic() && s.kind == SectionKind::Shell)
    throw InputError(s.where, "material '" + m.name +
                                  "' is orthotropic: orthotropic materials are for solid "
                                  "sections only (shells here are isotropic)");
  if (const MaterialProblem p = material_problem(m))
    throw InputError(s.where, "material '" + m.name + "': " + p.message);
  if (s.kind == SectionKind::Shell && !(s.thickness > 0.0))
    throw InputError(s.where, "section '" + s.group + "': thickness must be positive");
}

std::vector<int> element_sections(const Model& model) {
  const Mesh& mesh = model.mesh;
  std::vector<int> element_section(mesh.elements.size(), -1);
  for (size_t s = 0; s < model.sections.size(); ++s) {
    const Section& sec = model.sections[s];
    check_section(sec);
    const PhysicalGroup& g = require_group(mesh, sec.group, sec.where, "section");
    int used = 0;
    for (int e : g.elements) {
      const Element& el = mesh.elements[e];
      const bool shell = is_shell_type(el.type), solid = is_solid_type(el.type);
      // Before the skip below: is_solid_type() leaves tet4 out, so a tet4 would pass for a
      // lower-dimensional element and be dropped without a word.
      if (el.type == ElementType::Tet4)
        throw InputError(sec.where, "group '" + sec.group +
                                        "' has 4-node tetrahedra, which are too stiff for this job and not "
                                        "supported: mesh with second order (tet10)");
      if (!shell && !solid) continue;  // lower-dimensional elements only select nodes
      if (sec.kind == SectionKind::Shell && !shell)
        throw InputError(sec.where, "section '" + sec.group + "' is a shell section but the group has " +
                                        type_name(el.type) + " elements (use kind = \"solid\")");
      if (sec.kind == SectionKind::Solid && !solid)
        throw InputError(sec.where, "section '" + sec.group + "' is a solid section but the group has " +
                                        type_name(el.type) + " elements (use kind = \"shell\")");
      if (element_section[e] >= 0 && element_section[e] != int(s))
        throw InputError(sec.where, "group '" + sec.group + "' shares elements with section '" +
                                        model.sections[element_section[e]].group + "'");
      element_section[e] = int(s);
      ++used;
    }
    if (used == 0) throw InputError(sec.where, "section '" + sec.group + "': the group has no shell or solid elements");
  }
  return element_section;
}

// --- 2. DOF map -----------------------------------------------------------------------------------

DofSystem build_dof_system(const Model& model, const std::vector<int>& element_section) {
  const Mesh& mesh = model.mesh;
  DofSystem ds;

  // Nodes, reference nodes, active DOFs.
  ds.num_mesh_nodes = int(mesh.nodes.size());
  const int n_ref = int(model.point_masses.size() + model.rigid_links.size());
  ds.num_nodes = ds.num_mesh_nodes + n_ref;
  for (const auto& pm : model.point_masses) ds.reference_nodes.push_back(pm.position);
  for (const auto& rl : model.rigid_links) ds.reference_nodes.push_back(rl.reference);
  const int nfull = 6 * ds.num_nodes;
  ds.active.assign(nfull, 0);
  ds.fixed.assign(nfull, 0);
  std::vector<unsigned char> has_rotation(ds.num_nodes, 0);
  for (size_t e = 0; e < mesh.elements.size(); ++e) {
    if (element_section[e] < 0) continue;
    const Element& el = mesh.elements[e];
    const bool shell = is_shell_type(el.type);
    for (int n : el.nodes) {
      for (int d = 0; d < 3; ++d) ds.active[6 * n + d] = 1;
      if (shell) {
        for (int d = 3; d < 6; ++d) ds.active[6 * n + d] = 1;
        has_rotation[n] = 1;
      }
    }
  }
  for (int r = 0; r < n_ref; ++r) {
    const int n = ds.num_mesh_nodes + r;
    for (int d = 0; d < 6; ++d) ds.active[6 * n + d] = 1;
    has_rotation[n] = 1;
  }

  // Constraints.
  std::vector<LinearConstraint> constraints;
  auto link_group = [&](const std::string& group, int ref, const SourceRef& where, const char* what) {
    const PhysicalGroup& g = require_group(mesh, group, where, what);
    int linked = 0;
    for (int n : g.nodes) {
      if (!ds.active[6 * n]) continue;  // node of no structural element
      append_rigid_link(n, mesh.nodes[n], ds.num_mesh_nodes + ref, ds.reference_nodes[ref], has_rotation[n], where,
                        constraints);
      ++linked;
    }
    if (linked == 0)
      throw InputError(where, std::string(what) + ": group '" + group + "' has no nodes of a structural element");
  };
  // Rigid links first, then point masses. Several point masses may attach to one group (the tip
  // store: two masses on one rigid link): the group's nodes are linked once, to the first reference
  // node that claims it (a rigid link's or the first point mass's); a later point mass on the same
  // group becomes a rigid dependent of that reference node. Overlapping but different groups, or two
  // rigid links on one group, still meet "constrained twice" below.
  std::map<std::string, int> group_reference;  // attach group -> reference index that links its nodes
  for (size_t i = 0; i < model.rigid_links.size(); ++i) {
    const int ref = int(model.point_masses.size() + i);
    link_group(model.rigid_links[i].group, ref, model.rigid_links[i].where, "rigid_link");
    group_reference.emplace(model.rigid_links[i].group, ref);
  }
  for (size_t i = 0; i < model.point_masses.size(); ++i) {
    const PointMass& pm = model.point_masses[i];
    const auto first = group_reference.find(pm.attach);
    if (first == group_reference.end()) {
      link_group(pm.attach, int(i), pm.where, "point_mass attach");
      group_reference.emplace(pm.attach, int(i));
    } else {
      append_rigid_link(ds.num_mesh_nodes + int(i), pm.position, ds.num_mesh_nodes + first->second,
                        ds.reference_nodes[first->second], true, pm.where, constraints);
    }
  }
  for (const Tie& tie : model.ties) append_tie_constraints(mesh, tie, ds.active, has_rotation, constraints);

  for (const Fix& f : model.fixes) {
    const PhysicalGroup& g = require_group(mesh, f.group, f.where, "fix");
    for (int n : g.nodes)
      for (int d = 0; d < 6; ++d)
        if (f.dofs[d] && ds.active[6 * n + d]) ds.fixed[6 * n + d] = 1;
  }

  // Dependent DOFs: the last constraint on a DOF wins would be silent; two constraints on one DOF
  // are an error (over-constrained), as is a constraint on a fixed DOF.
  std::vector<int> constraint_of(nfull, -1);
  for (size_t c = 0; c < constraints.size(); ++c) {
    const int dof = constraints[c].dof;
    if (!ds.active[dof]) continue;
    if (constraint_of[dof] >= 0)
      throw InputError(constraints[c].where, "node " +
                                                 std::to_string(mesh.node_tags.empty() || dof / 6 >= ds.num_mesh_nodes
                                                                    ? dof / 6
                                                                    : mesh.node_tags[dof / 6]) +
                                                 " is constrained twice (two rigid links or ties share it)");
    if (ds.fixed[dof])
      throw InputError(constraints[c].where,
                       "a constrained node is also fixed: remove the node from the fix group or the link");
    constraint_of[dof] = int(c);
  }

  // Independent DOFs get reduced numbers, node by node (keeps the bandwidth of the mesh ordering).
  std::vector<int> reduced(nfull, -1);
  int nred = 0;
  for (int dof = 0; dof < nfull; ++dof)
    if (ds.active[dof] && !ds.fixed[dof] && constraint_of[dof] < 0) reduced[dof] = nred++;
  ds.num_reduced = nred;

  // T rows, resolving chains of constraints (a master that is itself dependent) depth-first.
  std::vector<std::vector<std::pair<int, double>>> trow(nfull);
  std::vector<unsigned char> state(nfull, 0);  // 0 new, 1 in progress, 2 done
  std::function<void(int)> resolve = [&](int dof) {
    if (state[dof] == 2) return;
    if (state[dof] == 1) throw InputError(constraints[constraint_of[dof]].where, "circular constraints");
    state[dof] = 1;
    std::vector<std::pair<int, double>> row;
    if (reduced[dof] >= 0) {
      row.push_back({reduced[dof], 1.0});
    } else if (constraint_of[dof] >= 0) {
      std::map<int, double> acc;
      for (auto [m, c] : constraints[constraint_of[dof]].terms) {
        if (c == 0.0 || !ds.active[m] || ds.fixed[m]) continue;
        resolve(m);
        for (auto [j, w] : trow[m]) acc[j] += c * w;
      }
      for (auto [j, w] : acc)
        if (w != 0.0) row.push_back({j, w});
    }
    trow[dof] = std::move(row);
    state[dof] = 2;
  };
  std::vector<Eigen::Triplet<double>> trip;
  for (int dof = 0; dof < nfull; ++dof) {
    if (!ds.active[dof]) continue;
    resolve(dof);
    for (auto [j, w] : trow[dof]) trip.emplace_back(dof, j, w);
  }
  // Rows hold distinct, ascending columns: T's rows are exactly the resolved rows.
  ds.T.resize(nfull, nred);
  ds.T.setFromTriplets(trip.begin(), trip.end());
  return ds;
}

// --- 3. Sparsity pattern --------------------------------------------------------------------------

SparsityPattern::SparsityPattern(const Model& model, const std::vector<int>& element_section, const DofSystem& ds) {
  // Column j of the pattern is the union, over the blocks that contain j, of their DOFs >= j:
  // built through the DOF -> block incidence in two passes (count, fill), one marker array per
  // thread, so that memory stays at the final pattern plus the block lists.
  const Mesh& mesh = model.mesh;
  const int nred = ds.num_reduced;
  num_reference_ = ds.num_nodes - ds.num_mesh_nodes;
  element_block_.assign(mesh.elements.size(), -1);
  {
    std::vector<int> dofs, red;
    auto add_block = [&](const std::vector<int>& full_dofs) {
      red.clear();
      for (int f : full_dofs)
        for (RowMajorT::InnerIterator it(ds.T, f); it; ++it) red.push_back(int(it.col()));
      std::sort(red.begin(), red.end());
      red.erase(std::unique(red.begin(), red.end()), red.end());
      block_dofs_.insert(block_dofs_.end(), red.begin(), red.end());
      block_start_.push_back(long(block_dofs_.size()));
    };
    for (size_t e = 0; e < mesh.elements.size(); ++e) {
      if (element_section[e] < 0) continue;
      element_dofs(mesh.elements[e], dofs);
      element_block_[e] = int(block_start_.size()) - 1;
      add_block(dofs);
    }
    for (int r = 0; r < num_reference_; ++r) {
      reference_dofs(ds.num_mesh_nodes + r, dofs);
      add_block(dofs);
    }
  }
  const long nblocks = long(block_start_.size()) - 1;
  // DOF -> blocks (CSR).
  std::vector<long> dof_start(nred + 1, 0);
  for (int j : block_dofs_) ++dof_start[j + 1];
  for (int j = 0; j < nred; ++j) dof_start[j + 1] += dof_start[j];
  std::vector<int> dof_blocks(block_dofs_.size());
  {
    std::vector<long> fill(dof_start.begin(), dof_start.end() - 1);
    for (long b = 0; b < nblocks; ++b)
      for (long k = block_start_[b]; k < block_start_[b + 1]; ++k) dof_blocks[fill[block_dofs_[k]]++] = int(b);
  }
  Eigen::SparseMatrix<double>& A = pattern_;
  A.resize(nred, nred);
  A.data().clear();
  int* outer = A.outerIndexPtr();
  std::vector<int> count(nred, 0);
  // Pass 1 counts, pass 2 fills: column j gathers the DOFs >= j of its blocks.
  for (int pass = 0; pass < 2; ++pass) {
#pragma omp parallel
    {
      std::vector<int> mark(nred, -1), rows;
#pragma omp for schedule(dynamic, 256)
      for (int j = 0; j < nred; ++j) {
        rows.clear();
        for (long q = dof_start[j]; q < dof_start[j + 1]; ++q) {
          const int b = dof_blocks[q];
          for (long k = block_start_[b]; k < block_start_[b + 1]; ++k) {
            const int i = block_dofs_[k];
            if (i >= j && mark[i] != j) {
              mark[i] = j;
              rows.push_back(i);
            }
          }
        }
        if (pass == 0) {
          count[j] = int(rows.size());
        } else {
          std::sort(rows.begin(), rows.end());
          std::copy(rows.begin(), rows.end(), A.innerIndexPtr() + outer[j]);
        }
      }
    }
    if (pass == 0) {
      outer[0] = 0;
      for (int j = 0; j < nred; ++j) outer[j + 1] = outer[j] + count[j];
      A.data().resize(outer[nred]);
      advise_huge_pages(A.valuePtr(), size_t(outer[nred]) * sizeof(double));
      advise_huge_pages(A.innerIndexPtr(), size_t(outer[nred]) * sizeof(int));
      std::fill(A.valuePtr(), A.valuePtr() + outer[nred], 0.0);
    }
  }
}

// --- 4. Assembler ---------------------------------------------------------------------------------

struct Assembler::Fill {
  const std::vector<Section>* sections = nullptr;        // properties per section
  const std::vector<PointMass>* point_masses = nullptr;  // nullptr: no point-mass kernel
  const SectionScales* scales = nullptr;
  int only_section = -1;  // >= 0: that section's elements only
};

Assembler::Assembler(const Model& model)
    : model_(model),
      element_section_(element_sections(model)),
      dofs_(build_dof_system(model, element_section_)),
      pattern_(model, element_section_, dofs_) {
  // Greedy colouring in element order. The resources an element writes are its mesh nodes (the
  // nodal masses) and its reduced DOFs (K and M; through rigid links and ties elements without a
  // common node can share one): it takes the lowest colour none of its resources has seen yet.
  const long ne = long(model.mesh.elements.size());
  const int nodes = int(model.mesh.nodes.size());
  std::vector<std::vector<int>> seen(size_t(nodes) + size_t(std::max(0, dofs_.num_reduced)));
  std::vector<int> color(size_t(ne), -1), stamp;
  int colors = 0;
  for (long e = 0; e < ne; ++e) {
    const int block = pattern_.element_block(int(e));
    if (element_section_[size_t(e)] < 0 || block < 0) continue;
    const auto for_each_resource = [&](auto&& f) {
      for (int n : model.mesh.elements[size_t(e)].nodes) f(size_t(n));
      const int* red = pattern_.block_dofs(block);
      for (int k = 0; k < pattern_.block_size(block); ++k) f(size_t(nodes) + size_t(red[k]));
    };
    for_each_resource([&](size_t r) {
      for (int c : seen[r]) stamp[size_t(c)] = int(e);
    });
    int c = 0;
    while (c < colors && stamp[size_t(c)] == int(e)) ++c;
    if (c == colors) {
      ++colors;
      stamp.push_back(-1);
    }
    color[size_t(e)] = c;
    for_each_resource([&](size_t r) { seen[r].push_back(c); });
  }
  color_start_.assign(size_t(colors) + 1, 0);
  for (long e = 0; e < ne; ++e)
    if (color[size_t(e)] >= 0) ++color_start_[size_t(color[size_t(e)]) + 1];
  for (int c = 0; c < colors; ++c) color_start_[size_t(c) + 1] += color_start_[size_t(c)];
  colored_elements_.resize(size_t(color_start_.back()));
  std::vector<long> next(color_start_.begin(), color_start_.end() - 1);
  for (long e = 0; e < ne; ++e)
    if (color[size_t(e)] >= 0) colored_elements_[size_t(next[size_t(color[size_t(e)])]++)] = e;
}

void Assembler::fill(const Fill& f, Eigen::SparseMatrix<double>& K, Eigen::SparseMatrix<double>& M,
                     AssembledSystem* sys) const {
  const Mesh& mesh = model_.mesh;
  const std::vector<Section>& sections = *f.sections;
  const int n_sections = int(sections.size());
  const DofSystem& ds = dofs_;
  std::vector<double> node_mass(ds.num_nodes, 0.0);
  double* nm = node_mass.data();
  const long ne = long(mesh.elements.size());
  std::vector<double> element_mass(ne, 0.0);
  std::vector<double> k_scale(n_sections, 1.0), m_scale(n_sections, 1.0);
  if (f.scales)
    for (int s = 0; s < n_sections; ++s) {
      k_scale[s] = scale_of(f.scales->stiffness, s);
      m_scale[s] = scale_of(f.scales->mass, s);
    }

  // Element kernels throw InputError on degenerate geometry; carry the first one (lowest element
  // number) out of the loop.
  std::string error_message;
  long error_element = ne;
  const int colors = int(color_start_.size()) - 1;
#pragma omp parallel
  {
    std::vector<int> dofs;
    ScatterWork work;
    for (int c = 0; c < colors; ++c)  // the implicit barrier of each loop separates the colours
#pragma omp for schedule(dynamic, 16)
    for (long k = color_start_[size_t(c)]; k < color_start_[size_t(c) + 1]; ++k) {
      const long e = colored_elements_[size_t(k)];
      const int s = element_section_[e];
      if (s < 0 || (f.only_section >= 0 && s != f.only_section)) continue;
      const Element& el = mesh.elements[e];
      const Section& sec = sections[s];
      try {
        ElementMatrices em = sec.kind == SectionKind::Shell
                                 ? shell_matrices(el.type, mesh.coordinates(el), sec.material, sec.thickness)
                                 : solid_matrices(el.type, mesh.coordinates(el), sec.material);
        const int per = sec.kind == SectionKind::Shell ? 6 : 3;
        double mx = 0.0;
        for (int a = 0; a < int(el.nodes.size()); ++a) {
          double row = 0.0;
          for (int b = 0; b < int(el.nodes.size()); ++b) row += em.M(per * a, per * b);
          row *= m_scale[s];
          mx += row;
          nm[el.nodes[a]] += row;  // the colour's elements share no node
        }
        element_mass[e] = mx;
        element_dofs(el, dofs);
        scatter(pattern_, ds.T, pattern_.element_block(int(e)), dofs, em.K, em.M, k_scale[s], m_scale[s], K, M, work);
      } catch (const InputError& err) {
#pragma omp critical
        if (e < error_element) {
          error_element = e;
          error_message = "element " + std::to_string(e + 1) + " of group '" + sec.group + "': " + err.message();
        }
      }
    }
  }
  if (!error_message.empty()) throw InputError(SourceRef{mesh.source, 0}, error_message);

  std::vector<double> group_mass(n_sections, 0.0);
  for (long e = 0; e < ne; ++e)
    if (element_section_[e] >= 0) group_mass[element_section_[e]] += element_mass[e];
  double total_mass = std::accumulate(group_mass.begin(), group_mass.end(), 0.0);
  std::vector<double> node_rotary_x(ds.num_nodes, 0.0);

  // Point masses, one more kernel: 6x6 rigid-body mass at the reference node (inertia about the
  // point itself).
  if (f.point_masses) {
    ScatterWork work;
    std::vector<int> dofs;
    for (size_t i = 0; i < f.point_masses->size(); ++i) {
      const PointMass& pm = (*f.point_masses)[i];
      if (!(pm.mass >= 0.0)) throw InputError(pm.where, "point_mass: mass must not be negative");
      Eigen::MatrixXd Me = Eigen::MatrixXd::Zero(6, 6), Ke = Eigen::MatrixXd::Zero(6, 6);
      Me.topLeftCorner<3, 3>() = pm.mass * Eigen::Matrix3d::Identity();
      Me.bottomRightCorner<3, 3>() = pm.inertia;
      reference_dofs(ds.num_mesh_nodes + int(i), dofs);
      scatter(pattern_, ds.T, pattern_.reference_block(int(i)), dofs, Ke, Me, 1.0, 1.0, K, M, work);
      total_mass += pm.mass;
      node_mass[ds.num_mesh_nodes + i] += pm.mass;
      node_rotary_x[ds.num_mesh_nodes + i] += pm.inertia(0, 0);
    }
  }
  if (sys) {
    sys->total_mass = total_mass;
    sys->group_mass = std::move(group_mass);
    sys->node_mass = std::move(node_mass);
    sys->node_rotary_x = std::move(node_rotary_x);
  }
}

AssembledSystem Assembler::assemble(const SectionScales& scales) const { return assemble(model_, scales); }

AssembledSystem Assembler::assemble(const Model& changed, const SectionScales& scales) const {
  const auto t0 = std::chrono::steady_clock::now();
  if (&changed != &model_) {
    bool same = changed.mesh.elements.size() == model_.mesh.elements.size() &&
                changed.mesh.nodes.size() == model_.mesh.nodes.size() &&
                changed.sections.size() == model_.sections.size() &&
                changed.point_masses.size() == model_.point_masses.size() &&
                changed.rigid_links.size() == model_.rigid_links.size() &&
                changed.fixes.size() == model_.fixes.size() && changed.ties.size() == model_.ties.size();
    for (size_t s = 0; same && s < changed.sections.size(); ++s)
      same =
          changed.sections[s].group == model_.sections[s].group && changed.sections[s].kind == model_.sections[s].kind;
    for (size_t i = 0; same && i < changed.fixes.size(); ++i)
      same = changed.fixes[i].group == model_.fixes[i].group && changed.fixes[i].dofs == model_.fixes[i].dofs;
    for (size_t i = 0; same && i < changed.rigid_links.size(); ++i)
      same = changed.rigid_links[i].group == model_.rigid_links[i].group &&
             changed.rigid_links[i].reference == model_.rigid_links[i].reference;
    for (size_t i = 0; same && i < changed.ties.size(); ++i)
      same = changed.ties[i].slave == model_.ties[i].slave && changed.ties[i].master == model_.ties[i].master &&
             changed.ties[i].tolerance == model_.ties[i].tolerance;
    for (size_t i = 0; same && i < changed.point_masses.size(); ++i)
      same = changed.point_masses[i].position == model_.point_masses[i].position &&
             changed.point_masses[i].attach == model_.point_masses[i].attach;
    if (!same)
      throw std::invalid_argument("Assembler::assemble: the changed model does not have the assembler's topology");
    for (const Section& s : changed.sections) check_section(s);
  }
  for (int v : {0, 1}) {
    const std::vector<double>& f = v ? scales.mass : scales.stiffness;
    if (!f.empty() && f.size() != model_.sections.size())
      throw std::invalid_argument("Assembler::assemble: one scale factor per section expected");
  }
  AssembledSystem sys;
  sys.dofs = dofs_;
  copy_with_huge_pages(pattern_.zero_matrix(), sys.K);
  copy_with_huge_pages(sys.K, sys.M);
  Fill f;
  f.sections = &changed.sections;
  f.point_masses = &changed.point_masses;
  f.scales = &scales;
  fill(f, sys.K, sys.M, &sys);
  drop_exact_zeros(sys.M);
  sys.assembly_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sys;
}

SectionMatrices Assembler::section_matrices(int s) const { return section_matrices(s, model_.sections.at(s)); }

SectionMatrices Assembler::section_matrices(int s, const Section& properties) const {
  const Section& own = model_.sections.at(s);
  if (properties.group != own.group || properties.kind != own.kind)
    throw std::invalid_argument("Assembler::section_matrices: the properties must keep the section's group and kind");
  check_section(properties);
  std::vector<Section> sections = model_.sections;
  sections[s] = properties;
  SectionMatrices out;
  copy_with_huge_pages(pattern_.zero_matrix(), out.K);
  copy_with_huge_pages(out.K, out.M);
  Fill f;
  f.sections = &sections;
  f.only_section = s;
  AssembledSystem masses;
  fill(f, out.K, out.M, &masses);
  out.mass = masses.group_mass[s];
  return out;
}

AssembledSystem assemble(const Model& model) {
  const auto t0 = std::chrono::steady_clock::now();
  Assembler a(model);
  // One use: the pattern's arrays become K's (no copy kept), and the DOF map moves into the result.
  AssembledSystem sys;
  sys.K.swap(a.pattern_.pattern_);  // Eigen 3.4's SparseMatrix has no move assignment: std::move copied
  copy_with_huge_pages(sys.K, sys.M);  // M is filled on K's pattern, then drops its exact zeros
  Assembler::Fill f;
  f.sections = &model.sections;
  f.point_masses = &model.point_masses;
  a.fill(f, sys.K, sys.M, &sys);
  drop_exact_zeros(sys.M);
  sys.dofs = std::move(a.dofs_);
  sys.assembly_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sys;
}

}  // namespace halewing::fem
