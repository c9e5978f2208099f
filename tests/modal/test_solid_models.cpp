// Model-level frequency tests of the solid elements: the uniform steel spar strip
// (0.4508 x 0.0127 x 0.00127 m, E = 200 GPa, nu = 0.3, rho = 7850 kg/m^3) clamped at x = 0 on all root
// nodes, meshed in code with hex8 (incompatible modes, one element through the thickness), hex20 and
// tet10, assembled and solved by the production path (fem::assemble, modal::run_modal).
//
// References (independent closed forms):
//   Bending, Euler-Bernoulli cantilever: f_n = lambda_n^2 / (2 pi L^2) sqrt(E I / (rho A)),
//   lambda = 1.8751040687, 4.6940911330, 7.8547574382; flap I = b t^3 / 12, chord I = t b^3 / 12.
//   Torsion, St Venant: f_1T = 1 / (4 L) sqrt(G J / (rho I_p)), I_p = b t (b^2 + t^2) / 12, and the
//   series solution for the rectangle (Timoshenko & Goodier, Theory of Elasticity, sec. 109)
//   J = b t^3 / 3 [1 - 192 / pi^5 (t / b) sum_{n odd} tanh(n pi b / (2 t)) / n^5].
//
// Which modulus for b/t = 10: E, not the plate modulus E / (1 - nu^2). In linear theory a free strip
// in bending takes the anticlastic curvature -nu kappa freely (Kirchhoff plate with M_y = 0 on the
// free edges gives M = E I kappa exactly), and the cylindrical-bending (plate) modulus applies only
// where the width is large compared with the spanwise bending wavelength, which keeps the interior
// from curving anticlastically. Here b / (half-wavelength of 3B, ~L/2.5 = 0.18 m) < 0.07: a beam.
// (Searle's parameter b^2 / (R t) decides the same question for finite deflections, not here.) The
// clamped root restrains the anticlastic curvature over a length ~b, which stiffens 1B by ~ 0.2 %,
// and restrains torsional warping over sqrt(E Gamma / (G J)) ~ 0.24 b = 3 mm (Gamma = b^3 t^3 / 144),
// ~ +0.7 % on 1T; both are inside the tolerances. The plate modulus would move the bending
// frequencies by +4.9 %, which these tolerances would reject.
//
// Tolerances: 1.5 % (hex20, tet10) and 2 % (hex8) on bending, 3 % on 1T. Meshes were chosen from a
// convergence study (ratios FE / theory, 1B 2B 3B 1C 1T):
//   hex8  60x10x1  1.0023 1.0029 1.0043 1.0019 1.0194   hex8 120x10x1 1.0020 1.0021 1.0024 1.0007 1.0188
//   hex8  60x4x1   1.0028 1.0034 1.0048 1.0019 1.0315   hex8  60x20x1 1.0022 1.0028 1.0041 1.0019 1.0134
//   hex20 30x4x1   1.0064 1.0075 1.0097 1.0018 1.0225   hex20 60x4x1  1.0039 1.0041 1.0045 1.0007 1.0195
//   hex20 120x4x1  1.0028 1.0028 1.0028 1.0002 1.0186   hex20 30x8x1  1.0062 1.0073 1.0095 1.0018 1.0162
//   tet10 30x4x1   1.0069 1.0081 1.0107 1.0025 1.0482   tet10 60x4x1  1.0042 1.0044 1.0050 1.0009 1.0285
//   tet10 90x6x1   1.0032 1.0033 1.0035 1.0004 1.0201   tet10 120x8x1 1.0028 1.0028 1.0029 1.0002 1.0162
// Bending converges O(h^2) in nx to +0.2..0.3 % (the root's Poisson restraint estimated above); 1T
// converges slowly in ny (the St Venant edge layer is ~t wide) toward the ~ +0.7 % warping restraint;
// the Kuhn tets of high aspect ratio (15 x 3 x 1.27 mm) are stiff in torsion. The meshes used
// (hex8 60x10x1, hex20 60x4x1, tet10 90x6x1) keep the discretization error at <= 1/3 of the
// bending tolerance and <= 2/3 of the torsion tolerance.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <vector>

#include "fem/assembly.hpp"
#include "fem/model.hpp"
#include "modal/eigensolver.hpp"
#include "modal/modal_analysis.hpp"

using namespace halewing;
using namespace halewing::fem;
using Eigen::Vector3d;

namespace {

constexpr double kL = 0.4508, kB = 0.0127, kT = 0.00127;
constexpr double kE = 200e9, kNu = 0.3, kRho = 7850.0;
constexpr double kPi = std::numbers::pi;

// Gmsh node order (manual, "Node ordering").
const int kHexCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
const int kHex20Edges[12][2] = {{0, 1}, {0, 3}, {0, 4}, {1, 2}, {1, 5}, {2, 3},
                                {2, 6}, {3, 7}, {4, 5}, {4, 7}, {5, 6}, {6, 7}};
const int kTet10Edges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}, {3, 1}};

// Structured strip [0, L] x [-b/2, b/2] x [-t/2, t/2]: hexes, or each cell cut into 6 Kuhn tets.
Model strip_model(ElementType type, int nx, int ny, int nz) {
  Model model;
  model.name = std::string("strip-") + type_name(type);
  Mesh& mesh = model.mesh;
  mesh.source = "<test_solid_models>";
  auto vid = [&](int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        mesh.nodes.push_back(Vector3d(kL * i / nx, kB * (double(j) / ny - 0.5), kT * (double(k) / nz - 0.5)));
  std::map<std::pair<int, int>, int> mid;
  auto midnode = [&](int a, int b) {
    const std::pair<int, int> key = std::minmax(a, b);
    auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    mesh.nodes.push_back(0.5 * (mesh.nodes[a] + mesh.nodes[b]));
    return mid[key] = int(mesh.nodes.size()) - 1;
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        int c[8];
        for (int a = 0; a < 8; ++a) c[a] = vid(i + kHexCorner[a][0], j + kHexCorner[a][1], k + kHexCorner[a][2]);
        if (type != ElementType::Tet10) {
          Element e{type, std::vector<int>(c, c + 8)};
          if (type == ElementType::Hex20)
            for (auto& ed : kHex20Edges) e.nodes.push_back(midnode(c[ed[0]], c[ed[1]]));
          mesh.elements.push_back(e);
          continue;
        }
        const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
        for (auto& p : perms) {
          int s[3] = {0, 0, 0};
          std::vector<int> v{vid(i, j, k)};
          s[p[0]] = 1;
          v.push_back(vid(i + s[0], j + s[1], k + s[2]));
          s[p[1]] = 1;
          v.push_back(vid(i + s[0], j + s[1], k + s[2]));
          v.push_back(vid(i + 1, j + 1, k + 1));
          const Vector3d& x0 = mesh.nodes[v[0]];
          if ((mesh.nodes[v[1]] - x0).dot((mesh.nodes[v[2]] - x0).cross(mesh.nodes[v[3]] - x0)) < 0)
            std::swap(v[1], v[2]);
          Element e{type, v};
          for (auto& ed : kTet10Edges) e.nodes.push_back(midnode(v[ed[0]], v[ed[1]]));
          mesh.elements.push_back(e);
        }
      }
  PhysicalGroup strip{"strip", 3, 1, {}, {}};
  for (int e = 0; e < int(mesh.elements.size()); ++e) strip.elements.push_back(e);
  for (int n = 0; n < int(mesh.nodes.size()); ++n) strip.nodes.push_back(n);
  PhysicalGroup root{"root", 2, 2, {}, {}};
  for (int n = 0; n < int(mesh.nodes.size()); ++n)
    if (mesh.nodes[n][0] == 0.0) root.nodes.push_back(n);
  mesh.groups = {strip, root};
  for (int n = 0; n < int(mesh.nodes.size()); ++n) mesh.node_tags.push_back(n + 1);

  const Material steel{"steel", kE, kNu, kRho};
  model.materials = {steel};
  Section sec;
  sec.group = "strip";
  sec.kind = SectionKind::Solid;
  sec.material = steel;
  model.sections = {sec};
  Fix fix;
  fix.group = "root";
  model.fixes = {fix};
  model.solver.modes = 8;
  return model;
}

// Mode content by cross-section kinematics: at each spanwise station fit the mean uz (flap), mean uy
// (lag), mean ux (axial) and the twist theta = sum(y uz - z uy) / sum(y^2 + z^2).
struct Reference {
  double f1B, f2B, f3B, f1C, f1T;
};

Reference beam_reference() {
  const double A = kB * kT, m = kRho * A;
  const double I_flap = kB * kT * kT * kT / 12.0, I_chord = kT * kB * kB * kB / 12.0;
  auto fb = [&](double lambda, double I) { return lambda * lambda / (2 * kPi * kL * kL) * std::sqrt(kE * I / m); };
  double sum = 0.0;
  for (int n = 1; n < 200; n += 2) sum += std::tanh(n * kPi * kB / (2 * kT)) / std::pow(n, 5);
  const double J = kB * kT * kT * kT / 3.0 * (1.0 - 192.0 / std::pow(kPi, 5) * (kT / kB) * sum);
  const double G = kE / (2 * (1 + kNu)), Ip = kB * kT * (kB * kB + kT * kT) / 12.0;
  return {fb(1.8751040687, I_flap), fb(4.6940911330, I_flap), fb(7.8547574382, I_flap), fb(1.8751040687, I_chord),
          1.0 / (4 * kL) * std::sqrt(G * J / (kRho * Ip))};
}

struct Labelled {
  std::vector<double> flap, lag, torsion;  // frequencies in ascending order
};

Labelled label_modes(const Model& model, const modal::ModalResult& r) {
  const Mesh& mesh = model.mesh;
  std::map<long, std::vector<int>> stations;
  for (int n = 0; n < int(mesh.nodes.size()); ++n) stations[std::lround(mesh.nodes[n][0] * 1e7)].push_back(n);
  Labelled out;
  for (int k = 0; k < int(r.frequencies_hz.size()); ++k) {
    double flap = 0, lag = 0, axial = 0, tors = 0;
    for (auto& [x, nodes] : stations) {
      double w = 0, v = 0, u = 0, num = 0, den = 0;
      for (int n : nodes) {
        const double y = mesh.nodes[n][1], z = mesh.nodes[n][2];
        const double ux = r.shapes(6 * n, k), uy = r.shapes(6 * n + 1, k), uz = r.shapes(6 * n + 2, k);
        u += ux, v += uy, w += uz;
        num += y * uz - z * uy;
        den += y * y + z * z;
      }
      const double c = double(nodes.size());
      flap += w * w / (c * c), lag += v * v / (c * c), axial += u * u / (c * c);
      const double theta = num / den, r2 = den / c;
      tors += theta * theta * r2;
    }
    const double mx = std::max({flap, lag, axial, tors});
    if (mx == flap)
      out.flap.push_back(r.frequencies_hz[k]);
    else if (mx == lag)
      out.lag.push_back(r.frequencies_hz[k]);
    else if (mx == tors)
      out.torsion.push_back(r.frequencies_hz[k]);
  }
  return out;
}

void check_strip(ElementType type, int nx, int ny, int nz, double bending_tol) {
  const Model model = strip_model(type, nx, ny, nz);
  const modal::ModalResult r = modal::run_modal(model, 8);
  const Reference ref = beam_reference();
  const Labelled l = label_modes(model, r);
  ASSERT_GE(l.flap.size(), 3u) << type_name(type);
  ASSERT_GE(l.lag.size(), 1u) << type_name(type);
  ASSERT_GE(l.torsion.size(), 1u) << type_name(type);
  // Converged solve (sanity only; eigensolver accuracy is tested in test_eigensolver). Frequencies are
  // Rayleigh quotients, so their error is far below these residuals (~1e-5 measured).
  for (size_t k = 0; k < r.residuals.size(); ++k) EXPECT_LT(r.residuals[k], 1e-3);
  std::printf("%s %dx%dx%d, %d DOFs: 1B %.4f 2B %.4f 3B %.4f 1C %.4f 1T %.4f (ratios to theory)\n", type_name(type), nx,
              ny, nz, r.system.dofs.num_reduced, l.flap[0] / ref.f1B, l.flap[1] / ref.f2B, l.flap[2] / ref.f3B,
              l.lag[0] / ref.f1C, l.torsion[0] / ref.f1T);
  EXPECT_NEAR(l.flap[0] / ref.f1B, 1.0, bending_tol) << "1B " << type_name(type);
  EXPECT_NEAR(l.flap[1] / ref.f2B, 1.0, bending_tol) << "2B " << type_name(type);
  EXPECT_NEAR(l.flap[2] / ref.f3B, 1.0, bending_tol) << "3B " << type_name(type);
  EXPECT_NEAR(l.lag[0] / ref.f1C, 1.0, bending_tol) << "1C " << type_name(type);
  EXPECT_NEAR(l.torsion[0] / ref.f1T, 1.0, 0.03) << "1T " << type_name(type);
  // The mass of the model is rho V exactly (consistent mass sums).
  EXPECT_NEAR(r.system.total_mass / (kRho * kL * kB * kT), 1.0, 1e-12);
}

TEST(SolidStripModel, ReferenceValuesAreTheKnownStripNumbers) {
  // Sanity of the closed forms themselves: f1B ~ 5.10 Hz is the f_ub of the reference data
  // (spar EI1 = 0.434 N m^2); 1C / 1B = b / t exactly; J / (b t^3 / 3) = 0.9370 for b/t = 10.
  const Reference ref = beam_reference();
  EXPECT_NEAR(ref.f1B, 5.10, 0.01);
  EXPECT_NEAR(ref.f1C / ref.f1B, kB / kT, 1e-12);
  // St Venant torsion constant of a 10:1 rectangle: beta = J / (b t^3) = 0.312 (Timoshenko & Goodier
  // table, b/t = 10: 0.312); recovered from f1T.
  const double G = kE / (2 * (1 + kNu)), Ip = kB * kT * (kB * kB + kT * kT) / 12.0;
  const double J = std::pow(ref.f1T * 4 * kL, 2) * kRho * Ip / G;
  EXPECT_NEAR(J / (kB * kT * kT * kT), 0.312, 0.0005);
}

TEST(SolidStripModel, Hex8IncompatibleOneElementThroughThickness) { check_strip(ElementType::Hex8, 60, 10, 1, 0.02); }

TEST(SolidStripModel, Hex20) { check_strip(ElementType::Hex20, 60, 4, 1, 0.015); }

TEST(SolidStripModel, Tet10) { check_strip(ElementType::Tet10, 90, 6, 1, 0.015); }

// fem::assemble fills M on K's pattern and then drops M's exact zeros (a solid's consistent mass
// couples only DOFs of one direction: per node pair 3 of K's 9 entries). The eigensolver forms
// K - sigma M by merging M's columns into K's; dropping zeros changes no sum (x + 0 = x), so the
// solve must equal the one with M stored on K's full pattern to the last bit.
TEST(SolidStripModel, MassMatrixDropsItsZerosAndSolvesAsOnTheStiffnessPattern) {
  const fem::AssembledSystem sys = fem::assemble(strip_model(ElementType::Hex20, 40, 4, 1));
  ASSERT_GT(sys.K.rows(), 1000);
  for (Eigen::Index q = 0; q < sys.M.nonZeros(); ++q) ASSERT_NE(sys.M.valuePtr()[q], 0.0);
  // One third of the off-diagonal node blocks, half of each diagonal one: below 0.4 of K's entries.
  EXPECT_LT(double(sys.M.nonZeros()), 0.4 * double(sys.K.nonZeros()));
  const Eigen::SparseMatrix<double> Mk = 0.0 * sys.K + sys.M;  // M's values on K's pattern
  ASSERT_EQ(Mk.nonZeros(), sys.K.nonZeros()) << "M has an entry outside K's pattern";
  modal::EigenSettings s;
  s.modes = 8;
  const modal::EigenResult a = modal::solve_lowest_modes(sys.K, sys.M, s);
  const modal::EigenResult b = modal::solve_lowest_modes(sys.K, Mk, s);
  ASSERT_EQ(a.eigenvalues.size(), 8);
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(a.eigenvalues(k), b.eigenvalues(k)) << "mode " << k + 1;
    EXPECT_EQ(a.residuals(k), b.residuals(k)) << "mode " << k + 1;
  }
  EXPECT_EQ((a.vectors - b.vectors).cwiseAbs().maxCoeff(), 0.0);
}

// The eigenvalue is the Rayleigh quotient of the extended-precision residual (modal::finish). In
// double, x^T K x of this one-element-thick strip carries up to eps |x|^T |K| |x| (the mode's
// eigenvalue_roundoff, 1.6e-4 of the first eigenvalue here), and another fill-reducing ordering,
// i.e. another rounding of the factor, moved every eigenvalue by 7 to 40 times this test's bound
// (the first by 3e-7 and 1e-6 of itself) before the quotient was taken in extended precision. Evaluated in x87
// extended precision (64-bit significand, 2^-11 of double's rounding), each solve's quotient is
// within 2^-11 of that level, so two orderings agree within 2 * 2^-11 of it.
TEST(SolidStripModel, OrderingsAgreeOnEveryEigenvalueWithinTheExtendedPrecisionLevel) {
  const fem::AssembledSystem sys = fem::assemble(strip_model(ElementType::Hex20, 40, 4, 1));
  modal::EigenSettings s;
  s.modes = 8;
  s.ordering = modal::Ordering::Metis;
  const modal::EigenResult metis = modal::solve_lowest_modes(sys.K, sys.M, s);
  for (modal::Ordering o : {modal::Ordering::Amd, modal::Ordering::Nesdis}) {
    s.ordering = o;
    const modal::EigenResult other = modal::solve_lowest_modes(sys.K, sys.M, s);
    for (int k = 0; k < 8; ++k) {
      const double level = std::ldexp(2.0, -11) * std::max(metis.roundoff_levels(k), other.roundoff_levels(k));
      EXPECT_LE(std::abs(metis.eigenvalues(k) - other.eigenvalues(k)), level)
          << "mode " << k + 1 << ": " << metis.eigenvalues(k) << " against " << other.eigenvalues(k)
          << " (round-off level in double " << metis.roundoff_levels(k) << ")";
    }
  }
}

// A model above modal's split size (20 000 DOFs) has each block of right-hand sides solved as two
// halves of its columns on two threads. Spectra's Lanczos solves one vector at a time (never split):
// both converge the Ritz values to 1e-10 of nu = 1/(lambda - sigma) and take the eigenvalue from the
// extended-precision Rayleigh quotient of their own vectors, so they agree within the level of that
// quotient's rounding (2^-11 of the double level each, as above; mode 1 here: 1.1e-9 of lambda apart,
// inside its 1.6e-7); a half solved into the wrong columns, or not at all, breaks the block method's
// Krylov relation and its result.
TEST(SolidStripModel, SplitBlockSolvesAgreeWithSingleVectorSolves) {
  const fem::AssembledSystem sys = fem::assemble(strip_model(ElementType::Hex20, 150, 6, 1));
  ASSERT_GT(sys.K.rows(), 20000);
  modal::EigenSettings s;
  s.modes = 6;
  s.method = modal::EigenMethod::Block;
  const modal::EigenResult block = modal::solve_lowest_modes(sys.K, sys.M, s);
  s.method = modal::EigenMethod::Spectra;
  const modal::EigenResult single = modal::solve_lowest_modes(sys.K, sys.M, s);
  ASSERT_EQ(block.eigenvalues.size(), 6);
  for (int k = 0; k < 6; ++k) {
    const double level = std::ldexp(2.0, -11) * std::max(block.roundoff_levels(k), single.roundoff_levels(k));
    EXPECT_LE(std::abs(block.eigenvalues(k) - single.eigenvalues(k)), level) << "mode " << k + 1;
    // The solver's own acceptance limit: one-element-thick hex20 strips sit at a residual floor of
    // 1.5e-6 to 1.1e-5 (modal/eigensolver.cpp), a wrong pair at 0.05 and more.
    EXPECT_LE(block.residuals(k), 1e-4) << "mode " << k + 1;
  }
}

}  // namespace
