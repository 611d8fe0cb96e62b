#pragma once
// A log-log plot as a PNG drawn with cairo (no display needed): point series joined by lines
// (circles or squares), dashed reference lines of a given slope through a given point, decade
// grid and labels, a title, axis captions and a legend. Written atomically.
// Inputs: the series (positive x, y only are drawn) and lines. Throws std::invalid_argument
// when no series has a point, std::runtime_error when the file cannot be written.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace anisometric {

using Rgb = std::array<double, 3>;

struct PlotSeries {
  std::vector<double> x, y;
  Rgb colour{0, 0, 0};
  bool squares = false;  // markers: squares, else circles
  std::string label;     // legend text
};

// y = y0 (x / x0)^slope through (x0, y0), dashed; in the legend when `label` is not empty.
struct ReferenceLine {
  double slope = 0, x0 = 1, y0 = 1;
  Rgb colour{0.25, 0.25, 0.25};
  double width = 2;
  std::string label;
};

struct LogLogPlot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;    // legend order; drawn last to first (the first on top)
  std::vector<ReferenceLine> lines;  // drawn under the series, listed after them in the legend
};

void write_loglog_png(const std::filesystem::path& path, const LogLogPlot& plot);

}  // namespace anisometric
