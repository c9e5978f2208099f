// Parametric HALE wing with the Gmsh SDK (OpenCASCADE): cross-section partition, segment-wise
// structured extrusion, physical groups, node detachment and ties for released bonds.
#include "meshes/wing_builder.hpp"

#include <gmsh.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <unordered_map>

#include "fem/errors.hpp"
#include "meshes/gmsh_io.hpp"

namespace halewing::meshes {
namespace {

enum class SegKind { Bay, Notch, Rib };

struct Segment {
  double x0, x1;
  SegKind kind;
  int layers;
};

// Spanwise layout: notches centred in each rib bay, rib slabs (solid ribs) or rib stations (shell ribs).
struct Layout {
  std::vector<double> rib_x;                         // rib mid-planes (shell) / stations
  std::vector<std::pair<double, double>> notches;    // [x0, x1]
  std::vector<std::pair<double, double>> rib_slabs;  // solid ribs
  std::vector<double> breaks;                        // segment ends, breaks[0] = 0, back() = L
  std::vector<Segment> segs;
};

Layout make_layout(const WingParams& p) {
  Layout lay;
  const double L = p.span, bay = L / p.rib_count;
  const bool solid_ribs = p.with_ribs && p.rib_model == PartModel::Solid;
  std::vector<double> br{0.0, L};
  for (int k = 1; k <= p.rib_count; ++k) {
    const double x = k * bay;
    lay.rib_x.push_back(x);
    if (p.with_ribs) {
      if (solid_ribs) {
        // The tip rib is flush with the tip; the others are centred on x_k.
        const double a = (k == p.rib_count) ? L - p.rib_thickness : x - p.rib_thickness / 2;
        const double b = (k == p.rib_count) ? L : x + p.rib_thickness / 2;
        lay.rib_slabs.emplace_back(a, b);
        br.push_back(a);
        br.push_back(b);
      } else {
        br.push_back(x);
      }
    }
    if (p.step_depth > 0) {
      const double xc = x - bay / 2;
      lay.notches.emplace_back(xc - p.notch_length / 2, xc + p.notch_length / 2);
      br.push_back(xc - p.notch_length / 2);
      br.push_back(xc + p.notch_length / 2);
    }
  }
  std::sort(br.begin(), br.end());
  const double eps = 1e-9 * L;
  for (double x : br)
    if (lay.breaks.empty() || x > lay.breaks.back() + eps) lay.breaks.push_back(x);
  lay.breaks.back() = L;
  for (size_t i = 0; i + 1 < lay.breaks.size(); ++i) {
    Segment s{lay.breaks[i], lay.breaks[i + 1], SegKind::Bay, 1};
    const double xm = 0.5 * (s.x0 + s.x1);
    for (auto [a, b] : lay.notches)
      if (xm > a && xm < b) s.kind = SegKind::Notch;
    for (auto [a, b] : lay.rib_slabs)
      if (xm > a && xm < b) s.kind = SegKind::Rib;
    s.layers = std::max(1, int(std::lround((s.x1 - s.x0) / p.span_size)));
    lay.segs.push_back(s);
  }
  return lay;
}

// Cross-section at x = 0: face 0 = fairing above the chord line, 1 = below, then the slot strips
// (strip i, half j: index 2 + 2 i + j; j = 0 below z = 0, 1 above).
struct CrossSection {
  std::vector<double> ys;              // strip boundaries across the slot
  std::vector<int> faces;              // occ face tags in index order
  std::vector<bool> edge_strip;        // per strip: removed in notches
  std::vector<int> midlines;           // per strip: the z = 0 curve (shell spar / root)
  int nstrips() const { return int(ys.size()) - 1; }
};

struct CurveCount {
  int tag, elements;
};

CrossSection build_cross_section(const WingParams& p, std::vector<CurveCount>& counts) {
  namespace occ = gmsh::model::occ;
  CrossSection xs;
  const double c = p.chord, b = p.spar_width, t = p.spar_thickness, w = p.notch_width();
  const double y_le = -p.spar_axis_chord_fraction * c, y_te = y_le + c;
  xs.ys = p.step_depth > 0 ? std::vector<double>{-b / 2, -w / 2, w / 2, b / 2} : std::vector<double>{-b / 2, b / 2};
  const int ns = xs.nstrips();
  const std::array<double, 3> zs{-t / 2, 0.0, t / 2};
  const int nt_half = std::max(1, (p.thickness_elements + 1) / 2);
  const double hw = b / p.width_elements;

  std::vector<std::array<int, 3>> P(ns + 1);
  for (int i = 0; i <= ns; ++i)
    for (int j = 0; j < 3; ++j) P[i][j] = occ::addPoint(0, xs.ys[i], zs[j]);
  std::vector<std::array<int, 3>> H(ns);     // H[i][j]: P[i][j] -> P[i+1][j]
  std::vector<std::array<int, 2>> V(ns + 1); // V[i][j]: P[i][j] -> P[i][j+1]
  std::vector<int> ny(ns);
  for (int i = 0; i < ns; ++i) {
    const double width = xs.ys[i + 1] - xs.ys[i];
    ny[i] = std::max(1, int(std::lround(width / hw)));
    for (int j = 0; j < 3; ++j) {
      H[i][j] = occ::addLine(P[i][j], P[i + 1][j]);
      counts.push_back({H[i][j], ny[i]});
    }
    xs.edge_strip.push_back(ns == 3 && i != 1);
    xs.midlines.push_back(H[i][1]);
  }
  for (int i = 0; i <= ns; ++i)
    for (int j = 0; j < 2; ++j) {
      V[i][j] = occ::addLine(P[i][j], P[i][j + 1]);
      counts.push_back({V[i][j], nt_half});
    }

  // NACA outline: nose (s < nose_fraction, z ~ sqrt(s), sampled with s = s_n u^2) and body splines.
  const int le = occ::addPoint(0, y_le, 0), te = occ::addPoint(0, y_te, 0);
  const double sn = p.nose_fraction;
  auto profile = [&](double sign, int& nose, int& body, double& body_len) {
    std::vector<int> pts{le};
    const int nn = 12, nb = 48;
    for (int k = 1; k <= nn; ++k) {
      const double u = double(k) / nn, s = sn * u * u;
      pts.push_back(occ::addPoint(0, y_le + s * c, sign * naca0012_half_thickness(s) * c));
    }
    nose = occ::addSpline(pts);
    std::vector<int> bpts{pts.back()};
    body_len = 0;
    double ylast = y_le + sn * c, zlast = sign * naca0012_half_thickness(sn) * c;
    for (int k = 1; k < nb; ++k) {
      const double u = double(k) / nb, s = sn + (1 - sn) * 0.5 * (1 - std::cos(M_PI * u));
      const double y = y_le + s * c, z = sign * naca0012_half_thickness(s) * c;
      body_len += std::hypot(y - ylast, z - zlast);
      ylast = y, zlast = z;
      bpts.push_back(occ::addPoint(0, y, z));
    }
    body_len += std::hypot(y_te - ylast, zlast);
    bpts.push_back(te);
    body = occ::addSpline(bpts);
    // The interior spline points are not part of the topology.
    gmsh::vectorpair loose;
    for (size_t k = 1; k + 1 < pts.size(); ++k) loose.push_back({0, pts[k]});
    for (size_t k = 1; k + 1 < bpts.size(); ++k) loose.push_back({0, bpts[k]});
    occ::remove(loose);
  };
  int nose_u, body_u, nose_l, body_l;
  double len_u, len_l;
  profile(+1.0, nose_u, body_u, len_u);
  profile(-1.0, nose_l, body_l, len_l);
  const int chord_l = occ::addLine(le, P[0][1]), chord_r = occ::addLine(P[ns][1], te);
  const int n_cl = std::max(1, int(std::lround((xs.ys[0] - y_le) / p.section_size)));
  const int n_cr = std::max(1, int(std::lround((y_te - xs.ys[ns]) / p.section_size)));
  int n_body = std::max(2, int(std::lround(len_u / p.section_size)));
  // An even number of boundary edges lets the Blossom recombination produce an all-quad face.
  int boundary = p.nose_elements + n_body + n_cl + n_cr + 2 * nt_half;
  for (int i = 0; i < ns; ++i) boundary += ny[i];
  if (boundary % 2) ++n_body;
  counts.push_back({chord_l, n_cl});
  counts.push_back({chord_r, n_cr});
  for (int cv : {nose_u, nose_l}) counts.push_back({cv, p.nose_elements});
  for (int cv : {body_u, body_l}) counts.push_back({cv, n_body});

  // Upper fairing: LE -> chord -> up the slot's left side -> along the slot top -> down -> chord -> TE -> back.
  std::vector<int> up{chord_l, V[0][1]};
  for (int i = 0; i < ns; ++i) up.push_back(H[i][2]);
  up.push_back(-V[ns][1]);
  up.push_back(chord_r);
  up.push_back(-body_u);
  up.push_back(-nose_u);
  std::vector<int> lo{chord_l, -V[0][0]};
  for (int i = 0; i < ns; ++i) lo.push_back(H[i][0]);
  lo.push_back(V[ns][0]);
  lo.push_back(chord_r);
  lo.push_back(-body_l);
  lo.push_back(-nose_l);
  xs.faces.push_back(occ::addPlaneSurface({occ::addCurveLoop(up)}));
  xs.faces.push_back(occ::addPlaneSurface({occ::addCurveLoop(lo)}));
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < 2; ++j)
      xs.faces.push_back(occ::addPlaneSurface({occ::addCurveLoop({H[i][j], V[i + 1][j], -H[i][j + 1], -V[i][j]})}));
  return xs;
}

struct Geometry {
  Layout lay;
  CrossSection xs;
  std::vector<std::vector<int>> vols;      // [segment][face index] volume tag
  std::vector<std::vector<int>> stations;  // [break][face index] face tag
};

void bbox(int dim, int tag, double& y0, double& z0, double& y1, double& z1) {
  double x0, x1;
  gmsh::model::getBoundingBox(dim, tag, x0, y0, z0, x1, y1, z1);
}

Geometry build_geometry(const WingParams& p) {
  namespace occ = gmsh::model::occ;
  Geometry g;
  g.lay = make_layout(p);
  std::vector<CurveCount> counts;
  g.xs = build_cross_section(p, counts);
  gmsh::vectorpair current;
  for (int f : g.xs.faces) current.push_back({2, f});
  g.stations.push_back(g.xs.faces);
  for (const Segment& s : g.lay.segs) {
    gmsh::vectorpair out;
    occ::extrude(current, s.x1 - s.x0, 0, 0, out, {s.layers}, {}, true);
    gmsh::vectorpair tops;
    std::vector<int> vols;
    for (size_t k = 1; k < out.size(); ++k)
      if (out[k].first == 3) {
        vols.push_back(out[k].second);
        tops.push_back(out[k - 1]);
      }
    if (vols.size() != current.size()) throw SolverError("wing builder: unexpected extrusion result");
    g.vols.push_back(vols);
    std::vector<int> st;
    for (auto [d, t] : tops) st.push_back(t);
    g.stations.push_back(st);
    current = tops;
  }
  occ::synchronize();
  // The extrusion output is taken to follow the input order; check it on the last segment.
  for (size_t f = 0; f < g.xs.faces.size(); ++f) {
    double a0, b0, a1, b1, c0, d0, c1, d1;
    bbox(2, g.xs.faces[f], a0, b0, a1, b1);
    bbox(3, g.vols.back()[f], c0, d0, c1, d1);
    const double tol = 1e-6 * p.chord;
    if (std::abs(a0 - c0) > tol || std::abs(b0 - d0) > tol || std::abs(a1 - c1) > tol || std::abs(b1 - d1) > tol)
      throw SolverError("wing builder: extruded volumes out of order");
  }
  for (auto [tag, n] : counts) gmsh::model::mesh::setTransfiniteCurve(tag, n + 1);
  for (size_t f = 2; f < g.xs.faces.size(); ++f) gmsh::model::mesh::setTransfiniteSurface(g.xs.faces[f]);
  for (int f : g.xs.faces) gmsh::model::mesh::setRecombine(2, f);
  return g;
}

// The z = 0 faces of strip i between x0 and x1 (shell spar mid-surface).
std::vector<int> midfaces(const Geometry& g, int strip, double x0, double x1, double tol) {
  gmsh::vectorpair found;
  gmsh::model::getEntitiesInBoundingBox(x0 - tol, g.xs.ys[strip] - tol, -tol, x1 + tol, g.xs.ys[strip + 1] + tol, tol,
                                        found, 2);
  std::vector<int> out;
  for (auto [d, t] : found) out.push_back(t);
  return out;
}

std::vector<int> lines_at(double x, double y0, double y1, double tol) {
  gmsh::vectorpair found;
  gmsh::model::getEntitiesInBoundingBox(x - tol, y0 - tol, -tol, x + tol, y1 + tol, tol, found, 1);
  std::vector<int> out;
  for (auto [d, t] : found) out.push_back(t);
  return out;
}

void add_group(int dim, std::vector<int> tags, const std::string& name) {
  std::sort(tags.begin(), tags.end());
  tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
  if (tags.empty()) return;
  const int tag = gmsh::model::addPhysicalGroup(dim, tags);
  gmsh::model::setPhysicalName(dim, tag, name);
}

// ---- fem::Mesh post-processing: faces of solids, node detachment, interface groups ----

struct Face {
  std::vector<int> nodes;  // corner nodes first, then mid-edge nodes (Quad8)
  int corners;
};

// Faces of a solid element in Gmsh node order (Gmsh manual, "Node ordering").
std::vector<Face> element_faces(const fem::Element& e) {
  using T = fem::ElementType;
  std::vector<Face> out;
  auto& n = e.nodes;
  if (e.type == T::Hex8 || e.type == T::Hex20) {
    static const int q[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
    // Hex20 edge nodes: 8:(0,1) 9:(0,3) 10:(0,4) 11:(1,2) 12:(1,5) 13:(2,3) 14:(2,6) 15:(3,7) 16:(4,5) 17:(4,7)
    // 18:(5,6) 19:(6,7).
    static const std::map<std::pair<int, int>, int> edge = {
        {{0, 1}, 8}, {{0, 3}, 9}, {{0, 4}, 10}, {{1, 2}, 11}, {{1, 5}, 12}, {{2, 3}, 13},
        {{2, 6}, 14}, {{3, 7}, 15}, {{4, 5}, 16}, {{4, 7}, 17}, {{5, 6}, 18}, {{6, 7}, 19}};
    for (auto& f : q) {
      Face face{{n[f[0]], n[f[1]], n[f[2]], n[f[3]]}, 4};
      if (e.type == T::Hex20)
        for (int k = 0; k < 4; ++k) {
          int a = f[k], b = f[(k + 1) % 4];
          face.nodes.push_back(n[edge.at({std::min(a, b), std::max(a, b)})]);
        }
      out.push_back(face);
    }
  } else if (e.type == T::Prism6) {
    out.push_back({{n[0], n[2], n[1]}, 3});
    out.push_back({{n[3], n[4], n[5]}, 3});
    out.push_back({{n[0], n[1], n[4], n[3]}, 4});
    out.push_back({{n[1], n[2], n[5], n[4]}, 4});
    out.push_back({{n[2], n[0], n[3], n[5]}, 4});
  }
  return out;
}

fem::ElementType face_type(const Face& f) {
  if (f.corners == 3) return f.nodes.size() == 6 ? fem::ElementType::Tri6 : fem::ElementType::Tri3;
  return f.nodes.size() == 8 ? fem::ElementType::Quad8 : fem::ElementType::Quad4;
}

std::vector<int> group_elements(const fem::Mesh& m, const std::string& name) {
  const fem::PhysicalGroup* g = m.find_group(name);
  return g ? g->elements : std::vector<int>{};
}

void refresh_group_nodes(fem::Mesh& m, fem::PhysicalGroup& g) {
  std::vector<int> nodes;
  for (int e : g.elements)
    for (int n : m.elements[e].nodes) nodes.push_back(n);
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  g.nodes = std::move(nodes);
}

void add_mesh_group(fem::Mesh& m, const std::string& name, int dim, const std::vector<fem::Element>& elems) {
  if (elems.empty()) return;
  fem::PhysicalGroup g;
  g.name = name;
  g.dim = dim;
  int tag = 0;
  for (auto& h : m.groups) tag = std::max(tag, h.tag);
  g.tag = tag + 1;
  for (auto& e : elems) {
    g.elements.push_back(int(m.elements.size()));
    m.elements.push_back(e);
  }
  refresh_group_nodes(m, g);
  m.groups.push_back(std::move(g));
}

// Boundary faces of the solid elements of `elems` that lie in the spar slot (|y| <= b/2, |z| <= t/2).
std::vector<Face> slot_faces(const fem::Mesh& m, const std::vector<int>& elems, double half_b, double half_t) {
  std::map<std::vector<int>, std::pair<Face, int>> faces;
  for (int e : elems)
    for (Face& f : element_faces(m.elements[e])) {
      std::vector<int> key(f.nodes.begin(), f.nodes.begin() + f.corners);
      std::sort(key.begin(), key.end());
      auto [it, inserted] = faces.try_emplace(key, f, 0);
      ++it->second.second;
    }
  const double tol = 1e-8;
  std::vector<Face> out;
  for (auto& [key, fc] : faces) {
    if (fc.second != 1) continue;
    bool inside = true;
    for (int n : fc.first.nodes) {
      const auto& X = m.nodes[n];
      if (std::abs(X.y()) > half_b + tol || std::abs(X.z()) > half_t + tol) inside = false;
    }
    if (inside) out.push_back(fc.first);
  }
  return out;
}

bool is_wide(const fem::Mesh& m, const Face& f) {
  const auto& X = m.nodes;
  Eigen::Vector3d nrm = f.corners == 4 ? Eigen::Vector3d((X[f.nodes[2]] - X[f.nodes[0]]).cross(X[f.nodes[3]] - X[f.nodes[1]]))
                                       : Eigen::Vector3d((X[f.nodes[1]] - X[f.nodes[0]]).cross(X[f.nodes[2]] - X[f.nodes[0]]));
  return std::abs(nrm.z()) > 0.7 * nrm.norm();
}

fem::Element to_element(const Face& f) { return fem::Element{face_type(f), f.nodes}; }

// Gives the elements of `detach` groups their own copies of the nodes they share with `keep`.
// Returns old -> new node index for the copied nodes.
std::unordered_map<int, int> detach_nodes(fem::Mesh& m, const std::vector<std::string>& keep,
                                          const std::vector<std::string>& detach) {
  std::set<int> keep_nodes;
  for (auto& k : keep)
    for (int e : group_elements(m, k))
      for (int n : m.elements[e].nodes) keep_nodes.insert(n);
  std::unordered_map<int, int> copy;
  long next_tag = 0;
  for (long t : m.node_tags) next_tag = std::max(next_tag, t);
  std::set<int> done_elements;
  for (auto& d : detach)
    for (int e : group_elements(m, d)) {
      if (!done_elements.insert(e).second) continue;
      for (int& n : m.elements[e].nodes) {
        if (!keep_nodes.count(n)) continue;
        auto it = copy.find(n);
        if (it == copy.end()) {
          const int idx = int(m.nodes.size());
          const Eigen::Vector3d X = m.nodes[n];
          m.nodes.push_back(X);
          m.node_tags.push_back(++next_tag);
          it = copy.emplace(n, idx).first;
        }
        n = it->second;
      }
    }
  for (auto& g : m.groups) refresh_group_nodes(m, g);
  return copy;
}

// Cuts the balsa at the rib planes `planes` (x values): every balsa node on a plane that is not in
// `keep` (the spar's nodes: a balsa bonded to the spar stays on them) gets one copy per side of the
// plane (side = whether the element's centroid lies below or above the plane), so the balsa shares no
// node with the rib there nor with the balsa of the neighbouring bay. Returns copy -> node it replaced.
std::unordered_map<int, int> cut_at_planes(fem::Mesh& m, const std::string& part, const std::vector<double>& planes,
                                           const std::set<int>& keep, double tol) {
  long next_tag = 0;
  for (long t : m.node_tags) next_tag = std::max(next_tag, t);
  std::map<std::pair<int, int>, int> copy;  // (node, side) -> copy
  std::unordered_map<int, int> source;
  // A node that only `part` uses keeps serving the first side that meets it (no orphan node is left).
  std::set<int> part_elements, used_elsewhere;
  for (int e : group_elements(m, part)) part_elements.insert(e);
  for (size_t e = 0; e < m.elements.size(); ++e)
    if (!part_elements.count(int(e)))
      for (int n : m.elements[e].nodes) used_elsewhere.insert(n);
  std::set<int> reused;
  for (int e : group_elements(m, part)) {
    fem::Element& el = m.elements[e];
    double xc = 0;
    for (int n : el.nodes) xc += m.nodes[n].x();
    xc /= double(el.nodes.size());
    for (int& n : el.nodes) {
      if (keep.count(n)) continue;
      const double x = m.nodes[n].x();
      bool on_plane = false;
      for (double xp : planes) on_plane |= std::abs(x - xp) < tol;
      if (!on_plane) continue;
      const int side = xc > x ? 1 : 0;
      auto it = copy.find({n, side});
      if (it == copy.end() && !used_elsewhere.count(n) && reused.insert(n).second)
        it = copy.emplace(std::make_pair(n, side), n).first;
      if (it == copy.end()) {
        const int idx = int(m.nodes.size());
        const Eigen::Vector3d X = m.nodes[n];
        m.nodes.push_back(X);
        m.node_tags.push_back(++next_tag);
        it = copy.emplace(std::make_pair(n, side), idx).first;
        source[idx] = n;
      }
      n = it->second;
    }
  }
  for (auto& g : m.groups) refresh_group_nodes(m, g);
  return source;
}

// Corner lines of an interface: edges shared by a wide face and a thin face.
std::vector<fem::Element> corner_lines(const fem::Mesh& m, const std::vector<Face>& faces, int order) {
  std::map<std::pair<int, int>, std::pair<int, int>> seen;  // edge -> (wide/thin mask, mid node)
  for (const Face& f : faces) {
    const int mask = is_wide(m, f) ? 1 : 2;
    for (int k = 0; k < f.corners; ++k) {
      int a = f.nodes[k], b = f.nodes[(k + 1) % f.corners];
      int mid = (int(f.nodes.size()) > f.corners) ? f.nodes[f.corners + k] : -1;
      auto& s = seen[{std::min(a, b), std::max(a, b)}];
      s.first |= mask;
      s.second = mid;
    }
  }
  std::vector<fem::Element> out;
  for (auto& [ab, s] : seen) {
    if (s.first != 3) continue;
    if (order == 2 && s.second >= 0)
      out.push_back({fem::ElementType::Line3, {ab.first, ab.second, s.second}});
    else
      out.push_back({fem::ElementType::Line2, {ab.first, ab.second}});
  }
  return out;
}

fem::Material scaled(fem::Material m, double f) {
  m.rho *= f;
  return m;
}

}  // namespace

WingMasses analytic_masses(const WingParams& p) {
  WingMasses m;
  const double b = p.spar_width, t = p.spar_thickness, w = p.notch_width();
  const double notch_area = p.step_depth > 0 ? p.rib_count * p.notch_length * (b - w) : 0.0;  // x-y plane
  m.spar = (p.span * b - notch_area) * t * p.steel.rho;
  const double a_naca = naca0012_area(p.chord), a_slot = b * t;
  const bool solid_ribs = p.with_ribs && p.rib_model == PartModel::Solid;
  if (p.with_ribs) {
    const bool slotted = solid_ribs || p.spar_model == PartModel::Solid;
    m.ribs = p.rib_count * p.rib_thickness * (a_naca - (slotted ? a_slot : 0.0)) * p.aluminium.rho;
  }
  if (p.with_balsa) {
    const double len = p.span - (solid_ribs ? p.rib_count * p.rib_thickness : 0.0);
    m.balsa = (len * (a_naca - a_slot) + notch_area * t) * p.balsa.rho;
  }
  if (p.with_store) m.store = p.store_mass;
  return m;
}

double mass_correction_factor(const WingParams& p, double target) {
  const WingMasses m = analytic_masses(p);
  if (!(target > m.store))
    throw InputError("", 0, "mass_correction.total_mass " + std::to_string(target) +
                                " kg must exceed the store mass " + std::to_string(m.store) + " kg");
  return (target - m.store) / m.structure();
}

WingParams apply_mass_correction(const WingParams& p) {
  if (!(p.total_mass > 0)) return p;
  const double f = mass_correction_factor(p, p.total_mass);
  WingParams q = p;
  q.steel.rho *= f;
  q.aluminium.rho *= f;
  q.balsa.rho *= f;
  return q;
}

fem::Model build_wing_model(const WingParams& params, const std::string& source) {
  check_wing_params(params, source);
  WingParams p;
  try {
    p = apply_mass_correction(params);
  } catch (const InputError& e) {
    throw InputError(source, 0, e.message());
  }
  const bool shell_spar = p.spar_model == PartModel::Shell;
  const bool solid_ribs = p.with_ribs && p.rib_model == PartModel::Solid;
  const double tol = 1e-5;  // OCC bounding boxes are inflated by the shape tolerance

  fem::Model model;
  model.name = "hale-wing";
  model.source = source;
  {
    GmshSession session(std::getenv("HALEWING_GMSH_VERBOSE") != nullptr);
    gmsh::model::add("hale-wing");
    Geometry g = build_geometry(p);
    const int nseg = int(g.lay.segs.size()), ns = g.xs.nstrips();

    std::vector<int> spar, ribs, balsa;
    for (int s = 0; s < nseg; ++s) {
      const Segment& seg = g.lay.segs[s];
      for (int i = 0; i < ns; ++i) {
        const bool present = !(seg.kind == SegKind::Notch && g.xs.edge_strip[i]);
        if (present) {
          if (shell_spar) {
            for (int f : midfaces(g, i, seg.x0, seg.x1, tol)) spar.push_back(f);
          } else {
            spar.push_back(g.vols[s][2 + 2 * i]);
            spar.push_back(g.vols[s][3 + 2 * i]);
          }
        } else if (p.with_balsa) {  // the fairing fills the notch
          balsa.push_back(g.vols[s][2 + 2 * i]);
          balsa.push_back(g.vols[s][3 + 2 * i]);
        }
      }
      if (seg.kind == SegKind::Rib) {
        ribs.push_back(g.vols[s][0]);
        ribs.push_back(g.vols[s][1]);
      } else if (p.with_balsa) {
        balsa.push_back(g.vols[s][0]);
        balsa.push_back(g.vols[s][1]);
      }
    }
    if (p.with_ribs && !solid_ribs) {
      for (size_t b = 0; b < g.lay.breaks.size(); ++b) {
        bool station = false;
        for (double x : g.lay.rib_x) station |= std::abs(g.lay.breaks[b] - x) < 1e-9 * p.span;
        if (!station) continue;
        ribs.push_back(g.stations[b][0]);
        ribs.push_back(g.stations[b][1]);
        if (shell_spar)  // the rib covers the whole profile and meets the spar mid-surface along z = 0
          for (size_t f = 2; f < g.stations[b].size(); ++f) ribs.push_back(g.stations[b][f]);
      }
    }
    add_group(shell_spar ? 2 : 3, spar, "spar");
    if (p.with_ribs) add_group(solid_ribs ? 3 : 2, ribs, "ribs");
    if (p.with_balsa) add_group(3, balsa, "balsa");
    const double hb = p.spar_width / 2;
    if (shell_spar) {
      add_group(1, g.xs.midlines, "root");
      add_group(1, lines_at(p.span, -hb, hb, tol), "tip");
    } else {
      add_group(2, std::vector<int>(g.stations.front().begin() + 2, g.stations.front().end()), "root");
      add_group(2, std::vector<int>(g.stations.back().begin() + 2, g.stations.back().end()), "tip");
    }
    if (p.with_balsa && p.clamp_balsa_at_root)
      add_group(2, {g.stations.front()[0], g.stations.front()[1]}, "balsa_root");

    gmsh::option::setNumber("Mesh.Algorithm", 6);  // Frontal-Delaunay; algorithm 8 + recombination crashes 4.8.4
    gmsh::option::setNumber("Mesh.RecombineAll", 1);
    gmsh::option::setNumber("Mesh.RecombinationAlgorithm", 1);  // Blossom
    gmsh::option::setNumber("Mesh.SecondOrderIncomplete", 1);  // serendipity quad8 / hex20
    // Mid-side nodes at the straight-edge midpoints: snapped onto the curved NACA contour they invert
    // the thin rib quad8s next to the trailing edge (non-positive Jacobian); the contour is then
    // resolved to the same O(h^2) as with first-order elements.
    gmsh::option::setNumber("Mesh.SecondOrderLinear", 1);
    gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
    const bool volumes = !shell_spar || solid_ribs || p.with_balsa;
    // Second order solids must be hex20 (no 15-node prisms in halewing): split every element into
    // hexahedra/quadrilaterals first; the mesh controls then give half the element size.
    if (p.order == 2 && volumes) gmsh::option::setNumber("Mesh.SubdivisionAlgorithm", 2);
    try {
      gmsh::model::mesh::generate(volumes ? 3 : 2);
      if (p.order == 2) gmsh::model::mesh::setOrder(2);
    } catch (const std::exception& e) {
      throw SolverError(std::string("wing mesh generation failed: ") + e.what());
    }
    model.mesh = mesh_from_current_gmsh_model(source);
  }
  fem::Mesh& mesh = model.mesh;

  // Every solid part around a shell spar, and a released balsa around a solid spar, becomes a
  // separate mesh; ties re-attach the bonded surfaces.
  std::vector<std::string> detach;
  if (p.with_balsa && (shell_spar || p.balsa_bond != BalsaBond::Perfect)) detach.push_back("balsa");
  if (shell_spar && solid_ribs) detach.push_back("ribs");
  std::vector<std::string> detach_with_faces = detach;
  if (p.clamp_balsa_at_root && p.with_balsa) detach_with_faces.push_back("balsa_root");
  std::unordered_map<int, int> copies;
  if (!detach.empty()) copies = detach_nodes(mesh, {"spar"}, detach_with_faces);

  // balsa.rib_bond = "none": the fairing of each bay is a separate segment. Cut the balsa at the rib
  // planes (shell ribs: the stations x_k, the tip rib included; solid ribs: both slab faces), with no
  // tie; it then holds on to the spar only (shared nodes or the ties below).
  std::unordered_map<int, int> rib_cut;  // balsa node copy -> the node it replaced
  if (p.with_balsa && p.with_ribs && p.balsa_rib_bond == BalsaRibBond::None) {
    const Layout lay = make_layout(p);
    std::vector<double> planes;
    if (solid_ribs)
      for (auto [a, b] : lay.rib_slabs) planes.insert(planes.end(), {a, b});
    else
      planes = lay.rib_x;
    std::set<int> spar_nodes;
    for (int e : group_elements(mesh, "spar"))
      for (int n : mesh.elements[e].nodes) spar_nodes.insert(n);
    rib_cut = cut_at_planes(mesh, "balsa", planes, spar_nodes, 1e-9 * p.span);
    // The root face group (if any) follows the balsa's nodes; it lies at x = 0, never on a rib plane.
  }

  const double hb = p.spar_width / 2, ht = p.spar_thickness / 2;
  const double tie_tol = shell_spar ? 1.05 * ht + 1e-6 : 1e-6;  // a shell's slot faces lie t_s/2 off its mid-surface
  auto tie = [&](const std::string& slave, const std::string& master) {
    if (!mesh.find_group(slave) || !mesh.find_group(master)) return;
    fem::Tie t;
    t.where = SourceRef{source, 0};
    t.slave = slave;
    t.master = master;
    t.tolerance = tie_tol;
    model.ties.push_back(t);
  };
  if (p.with_balsa) {
    std::vector<Face> faces = slot_faces(mesh, group_elements(mesh, "balsa"), hb, ht);
    std::vector<fem::Element> wide, thin, all;
    for (const Face& f : faces) (is_wide(mesh, f) ? wide : thin).push_back(to_element(f));
    for (const Face& f : faces) all.push_back(to_element(f));
    add_mesh_group(mesh, "balsa_spar", 2, all);
    add_mesh_group(mesh, "balsa_spar_wide", 2, wide);
    add_mesh_group(mesh, "balsa_spar_thin", 2, thin);
    add_mesh_group(mesh, "balsa_spar_corners", 1, corner_lines(mesh, faces, p.order));
    if (!shell_spar) {
      // The spar side of the same faces: the balsa-side nodes mapped back to the originals.
      std::unordered_map<int, int> back;
      for (auto [o, n] : copies) back[n] = o;
      for (auto [cut, n] : rib_cut) back[cut] = back.count(n) ? back[n] : n;  // through both detachments
      std::vector<fem::Element> swide, sthin;
      for (const Face& f : faces) {
        fem::Element e = to_element(f);
        for (int& n : e.nodes)
          if (back.count(n)) n = back[n];
        (is_wide(mesh, f) ? swide : sthin).push_back(e);
      }
      add_mesh_group(mesh, "spar_balsa_wide", 2, swide);
      add_mesh_group(mesh, "spar_balsa_thin", 2, sthin);
    }
    const std::string wide_master = shell_spar ? "spar" : "spar_balsa_wide";
    const std::string thin_master = shell_spar ? "spar" : "spar_balsa_thin";
    switch (p.balsa_bond) {
      case BalsaBond::Perfect:
        if (shell_spar) tie("balsa_spar", "spar");
        break;
      case BalsaBond::SlipThinEdges: tie("balsa_spar_wide", wide_master); break;
      case BalsaBond::SlipWideFaces: tie("balsa_spar_thin", thin_master); break;
      case BalsaBond::Corners: tie("balsa_spar_corners", wide_master); break;
    }
  }
  if (shell_spar && solid_ribs) {
    std::vector<fem::Element> rf;
    for (const Face& f : slot_faces(mesh, group_elements(mesh, "ribs"), hb, ht)) rf.push_back(to_element(f));
    add_mesh_group(mesh, "ribs_spar", 2, rf);
    tie("ribs_spar", "spar");
  }

  // Materials and sections.
  model.materials = {p.steel};
  if (p.with_ribs) model.materials.push_back(p.aluminium);
  if (p.with_balsa) model.materials.push_back(p.balsa);
  auto section = [&](const std::string& group, fem::SectionKind kind, const fem::Material& mat, double thickness) {
    fem::Section s;
    s.where = SourceRef{source, 0};
    s.group = group;
    s.kind = kind;
    s.material = mat;
    s.thickness = thickness;
    model.sections.push_back(s);
  };
  using K = fem::SectionKind;
  section("spar", shell_spar ? K::Shell : K::Solid, p.steel, shell_spar ? p.spar_thickness : 0.0);
  if (p.with_ribs)
    section("ribs", solid_ribs ? K::Solid : K::Shell, p.aluminium, solid_ribs ? 0.0 : p.rib_thickness);
  if (p.with_balsa) section("balsa", K::Solid, p.balsa, 0.0);
  fem::Fix fix;
  fix.where = SourceRef{source, 0};
  fix.group = "root";
  model.fixes.push_back(fix);
  if (p.with_balsa && p.clamp_balsa_at_root) {
    fix.group = "balsa_root";
    model.fixes.push_back(fix);
  }
  if (p.with_store) {
    // The dissertation's two point masses M/2 at y = +/- d = +/- sqrt(I_phi / M) on the chord line,
    // rigidly linked to the tip, are one rigid body: mass M at (L, 0, 0) with inertia about it
    // Ixx = Izz = 2 (M/2) d^2 = I_phi, Iyy = 0 (+ inertia_chordwise). One fem::PointMass carries it,
    // because two rigid links over the same tip nodes would constrain those nodes twice.
    fem::PointMass pm;
    pm.where = SourceRef{source, 0};
    pm.position = Eigen::Vector3d(p.store_x_position(), 0.0, 0.0);
    pm.mass = p.store_mass;
    pm.inertia(0, 0) = p.store_inertia_torsion;
    pm.inertia(2, 2) = p.store_inertia_torsion;
    pm.inertia(1, 1) = p.store_inertia_chordwise;
    pm.attach = "tip";
    model.point_masses.push_back(pm);
  }
  return model;
}

void write_mesh_msh(const fem::Mesh& mesh, const std::string& path) {
  namespace fs = std::filesystem;
  auto gmsh_type = [](fem::ElementType t) {
    using T = fem::ElementType;
    switch (t) {
      case T::Point1: return 15;
      case T::Line2: return 1;
      case T::Line3: return 8;
      case T::Tri3: return 2;
      case T::Tri6: return 9;
      case T::Quad4: return 3;
      case T::Quad8: return 16;
      case T::Tet4: return 4;
      case T::Tet10: return 11;
      case T::Hex8: return 5;
      case T::Hex20: return 17;
      case T::Prism6: return 6;
    }
    return 0;
  };
  {
    GmshSession session;
    gmsh::model::add("hale-wing");
    // One discrete entity per set of groups an element belongs to (MSH 4 attaches groups to entities).
    std::vector<std::vector<int>> member(mesh.elements.size());
    for (size_t g = 0; g < mesh.groups.size(); ++g)
      for (int e : mesh.groups[g].elements) member[e].push_back(int(g));
    std::map<std::pair<int, std::vector<int>>, int> entity;
    std::map<int, std::map<int, std::pair<std::vector<std::size_t>, std::vector<std::size_t>>>> content;
    int max_dim = 0, node_entity = 0;
    for (size_t e = 0; e < mesh.elements.size(); ++e) {
      if (member[e].empty()) continue;
      const int dim = fem::dimension(mesh.elements[e].type);
      auto key = std::make_pair(dim, member[e]);
      auto it = entity.find(key);
      if (it == entity.end()) {
        it = entity.emplace(key, gmsh::model::addDiscreteEntity(dim)).first;
        if (dim >= max_dim) max_dim = dim, node_entity = it->second;
      }
      auto& c = content[it->second][gmsh_type(mesh.elements[e].type)];
      c.first.push_back(e + 1);
      for (int n : mesh.elements[e].nodes) c.second.push_back(std::size_t(n + 1));
    }
    std::vector<std::size_t> tags(mesh.nodes.size());
    std::vector<double> xyz;
    for (size_t n = 0; n < mesh.nodes.size(); ++n) {
      tags[n] = n + 1;
      for (int k = 0; k < 3; ++k) xyz.push_back(mesh.nodes[n][k]);
    }
    gmsh::model::mesh::addNodes(max_dim, node_entity, tags, xyz);
    for (auto& [ent, bytype] : content)
      for (auto& [type, c] : bytype) gmsh::model::mesh::addElementsByType(ent, type, c.first, c.second);
    for (size_t g = 0; g < mesh.groups.size(); ++g) {
      std::vector<int> ents;
      for (auto& [key, ent] : entity)
        if (std::find(key.second.begin(), key.second.end(), int(g)) != key.second.end()) ents.push_back(ent);
      if (ents.empty()) continue;
      const int tag = gmsh::model::addPhysicalGroup(mesh.groups[g].dim, ents);
      gmsh::model::setPhysicalName(mesh.groups[g].dim, tag, mesh.groups[g].name);
    }
    gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
    gmsh::option::setNumber("Mesh.Binary", 0);
    try {
      gmsh::write(path);
    } catch (const std::exception& e) {
      std::error_code ec;
      fs::remove(path, ec);
      throw InputError(path, 0, std::string("cannot write mesh: ") + e.what());
    }
  }
}

void write_wing_msh(const WingParams& p, const std::string& path) {
  const fem::Model model = build_wing_model(p, path);
  write_mesh_msh(model.mesh, path);
}

}  // namespace halewing::meshes
