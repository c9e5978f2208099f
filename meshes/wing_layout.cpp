#include "meshes/wing_layout.hpp"

#include <algorithm>
#include <cmath>

namespace halewing::meshes {

Layout make_layout(const WingParams& p) {
  Layout lay;
  const double L = p.span, bay = L / p.rib_count;
  const bool solid_ribs = p.with_ribs && p.rib_model == PartModel::Solid;
  std::vector<double> br{0.0, L};
  for (int k = 1; k <= p.rib_count; ++k) {
    const double x = k * bay;
    lay.rib_x.push_back(x);
    if (p.with_ribs || p.balsa_cut_at_ribs()) {  // without ribs: a station break for the balsa cut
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
      // notches_per_bay notches, each centred in its sub-bay of bay / k; contiguous when k l_N = bay
      // (the notch is clipped to its sub-bay against round-off in the validated k l_N <= bay).
      const int k_n = p.notches_per_bay;
      const double sub = bay / k_n, half = std::min(p.notch_length, sub) / 2;
      for (int j = 0; j < k_n; ++j) {
        // (k = 1 keeps the former expression, so the default layout is bit-identical)
        const double xc = k_n == 1 ? x - bay / 2 : x - bay + (j + 0.5) * sub;
        lay.notches.emplace_back(xc - half, xc + half);
        br.push_back(xc - half);
        br.push_back(xc + half);
      }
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

}  // namespace halewing::meshes
