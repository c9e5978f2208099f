// PLplot line plots; see plot.hpp.
#include "io/plot.hpp"

#include <plplot/plstream.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace halewing::io {
namespace {

struct Rgb {
  int r, g, b;
};
// Colour cycle (Okabe-Ito, readable for colour-blind readers), then black for axes.
const Rgb kCycle[] = {{0, 114, 178}, {213, 94, 0}, {0, 158, 115}, {204, 121, 167},
                      {230, 159, 0}, {86, 180, 233}, {120, 120, 120}, {240, 228, 66}};
constexpr int kCycleSize = 8;
// Marker shapes (Hershey glyphs, drawn with plstring so the plot and the legend use the same
// glyph): open circle, square, triangle, diamond, cross, plus, filled square, filled triangle.
const char* const kGlyphs[] = {"#(840)", "#(841)", "#(842)", "#(843)", "#(846)", "#(845)", "#(851)", "#(852)"};
constexpr int kGlyphCount = 8;

}  // namespace

void write_line_plot(const std::filesystem::path& path, const std::string& title, const std::string& xlabel,
                     const std::string& ylabel, const std::vector<Series>& series, const PlotOptions& opt) {
  const std::string ext = path.extension().string();
  const char* device = (ext == ".svg") ? "svgcairo" : (ext == ".png") ? "pngcairo" : nullptr;
  if (!device) throw std::runtime_error("write_line_plot: unsupported extension '" + ext + "' (use .png or .svg)");
  double xmin = opt.xmin, xmax = opt.xmax, ymin = opt.ymin, ymax = opt.ymax;
  if (!(xmin < xmax) || !(ymin < ymax)) {
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const auto& s : series)
      for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        x0 = std::min(x0, s.x[i]);
        x1 = std::max(x1, s.x[i]);
        y0 = std::min(y0, s.y[i]);
        y1 = std::max(y1, s.y[i]);
      }
    if (!std::isfinite(x0)) { x0 = 0; x1 = 1; y0 = 0; y1 = 1; }
    if (x1 <= x0) { x0 -= 0.5; x1 += 0.5; }
    if (y1 <= y0) { y0 -= 0.5; y1 += 0.5; }
    const double py = 0.05 * (y1 - y0);
    if (!(opt.xmin < opt.xmax)) { xmin = x0; xmax = x1; }
    if (!(opt.ymin < opt.ymax)) { ymin = y0 - py; ymax = y1 + py; }
  }
  AtomicPath out(path);
  {
    auto pls = std::make_unique<plstream>();
    pls->sdev(device);
    pls->sfnam(out.temp().string().c_str());
    pls->spage(0, 0, opt.width_px, opt.height_px, 0, 0);
    pls->scolbg(255, 255, 255);
    pls->scol0(1, 0, 0, 0);  // axes and labels
    for (int i = 0; i < kCycleSize; ++i) pls->scol0(2 + i, kCycle[i].r, kCycle[i].g, kCycle[i].b);
    pls->init();
    pls->col0(1);
    pls->env(xmin, xmax, ymin, ymax, 0, 0);
    pls->lab(xlabel.c_str(), ylabel.c_str(), title.c_str());
    std::vector<PLINT> opts, line_colors, line_styles, symbol_colors, symbol_numbers, text_colors;
    std::vector<PLFLT> line_widths, symbol_scales;
    std::vector<const char*> texts, symbols;
    int next = 0;
    for (const auto& s : series) {
      const int index = s.color >= 0 ? s.color : next++;
      const int c = 2 + (index % kCycleSize);
      const int style = std::clamp(s.style, 1, 8);
      const char* glyph = kGlyphs[(s.glyph >= 0 ? s.glyph : index) % kGlyphCount];
      const PLINT n = static_cast<PLINT>(std::min(s.x.size(), s.y.size()));
      pls->col0(c);
      if (s.line && n > 1) {
        pls->width(2.0);
        pls->lsty(style);
        pls->line(n, s.x.data(), s.y.data());
        pls->lsty(1);
      }
      if (s.marker && n > 0) {
        pls->width(1.0);
        pls->string(n, s.x.data(), s.y.data(), glyph);
      }
      if (s.label.empty()) continue;
      opts.push_back((s.line || s.legend_line ? PL_LEGEND_LINE : 0) | (s.marker ? PL_LEGEND_SYMBOL : 0));
      line_colors.push_back(c);
      line_styles.push_back(style);
      line_widths.push_back(2.0);
      symbol_colors.push_back(c);
      symbol_scales.push_back(1.0);
      symbol_numbers.push_back(3);
      symbols.push_back(glyph);
      text_colors.push_back(1);
      texts.push_back(s.label.c_str());
    }
    if (opt.legend && !texts.empty()) {
      PLFLT lw = 0, lh = 0;
      pls->width(1.0);
      pls->legend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE,
                  0.02, 0.02, 0.14, 0, 1, 1, 0, 0, static_cast<PLINT>(texts.size()), opts.data(), 1.0, 0.8, 2.0, 0.0,
                  text_colors.data(), texts.data(), nullptr, nullptr, nullptr, nullptr, line_colors.data(),
                  line_styles.data(), line_widths.data(), symbol_colors.data(), symbol_scales.data(),
                  symbol_numbers.data(), symbols.data());
    }
  }  // plstream destructor closes and flushes the file
  if (!std::filesystem::exists(out.temp()) || std::filesystem::file_size(out.temp()) == 0)
    throw std::runtime_error("PLplot did not write " + path.string());
  out.commit();
}

}  // namespace halewing::io
