#pragma once
// Small PLplot wrapper: 2-D line/marker plots written to PNG (pngcairo) or SVG (svgcairo), chosen
// by the file extension. White background, black axes, a fixed colour cycle (PLplot's default
// palette is red on black), dash patterns and marker shapes so that curves also differ in grey. Files are written atomically (io/atomic_file.hpp).
#include <filesystem>
#include <string>
#include <vector>

namespace halewing::io {

struct Series {
  std::string label;
  std::vector<double> x, y;
  bool line = true;    // connect the points
  bool marker = false; // draw a symbol at each point
  int color = -1;      // index into the colour cycle; -1 = next
  int style = 1;       // PLplot line style: 1 solid, 2-8 its predefined dash patterns
  int glyph = -1;      // index into the marker-shape cycle; -1 = the colour's index
  // A marker series whose curve is drawn by a separate, unlabelled series: its legend entry shows
  // that curve's line (style and colour) through the symbol, so figures read in black and white.
  bool legend_line = false;
};

struct PlotOptions {
  int width_px = 900, height_px = 600;
  bool legend = true;
  // Axis limits; when min >= max the limits come from the data.
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
};

// Throws std::runtime_error when PLplot cannot write the file; the target is then untouched.
void write_line_plot(const std::filesystem::path& path, const std::string& title, const std::string& xlabel,
                     const std::string& ylabel, const std::vector<Series>& series, const PlotOptions& options = {});

}  // namespace halewing::io
