// Log-log plots with cairo; see loglog_plot.hpp.
#include "anisometric/adapt/io/loglog_plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "anisometric/adapt/io/atomic_file.hpp"

namespace anisometric {

namespace {

constexpr int kWidth = 960, kHeight = 720;
constexpr double kLeft = 110, kRight = 30, kTop = 60, kBottom = 80;
constexpr double kPlotWidth = kWidth - kLeft - kRight, kPlotHeight = kHeight - kTop - kBottom;
constexpr double kDash[] = {10, 6};

// The visible decades (log10), a margin around the points, at least half a decade each way.
struct Frame {
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  double X(double lx) const { return kLeft + (lx - xmin) / (xmax - xmin) * kPlotWidth; }
  double Y(double ly) const { return kTop + (ymax - ly) / (ymax - ymin) * kPlotHeight; }
};

bool drawable(double x, double y) { return x > 0 && y > 0 && std::isfinite(x) && std::isfinite(y); }

Frame frame_of(const LogLogPlot& plot) {
  Frame f;
  for (const PlotSeries& s : plot.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!drawable(s.x[i], s.y[i])) continue;
      f.xmin = std::min(f.xmin, std::log10(s.x[i])), f.xmax = std::max(f.xmax, std::log10(s.x[i]));
      f.ymin = std::min(f.ymin, std::log10(s.y[i])), f.ymax = std::max(f.ymax, std::log10(s.y[i]));
    }
  if (!std::isfinite(f.xmin)) throw std::invalid_argument("log-log plot: nothing to plot");
  f.xmin = std::floor(f.xmin * 4 - 0.4) / 4, f.xmax = std::ceil(f.xmax * 4 + 0.4) / 4;
  f.ymin = std::floor(f.ymin * 4 - 0.4) / 4, f.ymax = std::ceil(f.ymax * 4 + 0.4) / 4;
  if (f.xmax - f.xmin < 0.5) f.xmax = f.xmin + 0.5;
  if (f.ymax - f.ymin < 0.5) f.ymax = f.ymin + 0.5;
  return f;
}

// Grid lines at 1..9 x 10^d, decades labelled (and 2, 5 on short ranges).
void draw_grid(cairo_t* cr, const Frame& f, bool vertical) {
  const double lo = vertical ? f.xmin : f.ymin, hi = vertical ? f.xmax : f.ymax;
  for (int d = static_cast<int>(std::floor(lo)); d <= static_cast<int>(std::ceil(hi)); ++d)
    for (int m = 1; m <= 9; ++m) {
      const double v = d + std::log10(static_cast<double>(m));
      if (v < lo - 1e-9 || v > hi + 1e-9) continue;
      const double g = m == 1 ? 0.80 : 0.92;
      cairo_set_source_rgb(cr, g, g, g);
      if (vertical) cairo_move_to(cr, f.X(v), kTop), cairo_line_to(cr, f.X(v), kTop + kPlotHeight);
      else cairo_move_to(cr, kLeft, f.Y(v)), cairo_line_to(cr, kLeft + kPlotWidth, f.Y(v));
      cairo_stroke(cr);
      if (!(m == 1 || (hi - lo < 2.6 && (m == 2 || m == 5)))) continue;
      const std::string label = m == 1 ? fmt::format("1e{}", d) : fmt::format("{}e{}", m, d);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_font_size(cr, 15);
      cairo_text_extents_t ext;
      cairo_text_extents(cr, label.c_str(), &ext);
      if (vertical) cairo_move_to(cr, f.X(v) - ext.width / 2, kTop + kPlotHeight + 22);
      else cairo_move_to(cr, kLeft - ext.width - 8, f.Y(v) + ext.height / 2);
      cairo_show_text(cr, label.c_str());
    }
}

void draw_axes(cairo_t* cr, const Frame& f) {
  cairo_set_line_width(cr, 1);
  draw_grid(cr, f, true);
  draw_grid(cr, f, false);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.5);
  cairo_rectangle(cr, kLeft, kTop, kPlotWidth, kPlotHeight);
  cairo_stroke(cr);
}

void draw_line(cairo_t* cr, const Frame& f, const ReferenceLine& l) {
  const double cx = std::log10(l.x0), cy = std::log10(l.y0);
  cairo_set_dash(cr, kDash, 2, 0);
  cairo_set_source_rgb(cr, l.colour[0], l.colour[1], l.colour[2]);
  cairo_set_line_width(cr, l.width);
  cairo_move_to(cr, f.X(f.xmin), f.Y(cy + l.slope * (f.xmin - cx)));
  cairo_line_to(cr, f.X(f.xmax), f.Y(cy + l.slope * (f.xmax - cx)));
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
}

void draw_series(cairo_t* cr, const Frame& f, const PlotSeries& s) {
  cairo_set_source_rgb(cr, s.colour[0], s.colour[1], s.colour[2]);
  cairo_set_line_width(cr, 2.5);
  bool first = true;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!drawable(s.x[i], s.y[i])) continue;
    const double x = f.X(std::log10(s.x[i])), y = f.Y(std::log10(s.y[i]));
    first ? cairo_move_to(cr, x, y) : cairo_line_to(cr, x, y);
    first = false;
  }
  cairo_stroke(cr);
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!drawable(s.x[i], s.y[i])) continue;
    const double x = f.X(std::log10(s.x[i])), y = f.Y(std::log10(s.y[i]));
    if (s.squares) cairo_rectangle(cr, x - 5, y - 5, 10, 10);
    else cairo_arc(cr, x, y, 5.5, 0, 2 * M_PI);
    cairo_fill(cr);
  }
}

// The lines, then the series from the last to the first, clipped to the plot area.
void draw_data(cairo_t* cr, const Frame& f, const LogLogPlot& plot) {
  cairo_save(cr);
  cairo_rectangle(cr, kLeft, kTop, kPlotWidth, kPlotHeight);
  cairo_clip(cr);
  for (const ReferenceLine& l : plot.lines) draw_line(cr, f, l);
  for (auto s = plot.series.rbegin(); s != plot.series.rend(); ++s) draw_series(cr, f, *s);
  cairo_restore(cr);
}

void draw_labels(cairo_t* cr, const LogLogPlot& plot) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, 20);
  cairo_move_to(cr, kLeft, 38);
  cairo_show_text(cr, plot.title.c_str());
  cairo_set_font_size(cr, 17);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, plot.x_label.c_str(), &ext);
  cairo_move_to(cr, kLeft + kPlotWidth / 2 - ext.width / 2, kHeight - 22);
  cairo_show_text(cr, plot.x_label.c_str());
  cairo_text_extents(cr, plot.y_label.c_str(), &ext);
  cairo_save(cr);
  cairo_move_to(cr, 30, kTop + kPlotHeight / 2 + ext.width / 2);
  cairo_rotate(cr, -M_PI / 2);
  cairo_show_text(cr, plot.y_label.c_str());
  cairo_restore(cr);
}

struct LegendEntry {
  std::string text;
  Rgb colour;
  int kind;  // 0 circle, 1 square, 2 dashed
};

void draw_legend_entry(cairo_t* cr, const LegendEntry& e, double bx, double y) {
  cairo_set_source_rgb(cr, e.colour[0], e.colour[1], e.colour[2]);
  if (e.kind == 2) cairo_set_dash(cr, kDash, 2, 0);
  cairo_set_line_width(cr, e.kind == 2 ? 2 : 2.5);
  cairo_move_to(cr, bx + 8, y - 5);
  cairo_line_to(cr, bx + 42, y - 5);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  if (e.kind == 0) cairo_arc(cr, bx + 25, y - 5, 5, 0, 2 * M_PI), cairo_fill(cr);
  if (e.kind == 1) cairo_rectangle(cr, bx + 20, y - 10, 10, 10), cairo_fill(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, bx + 50, y);
  cairo_show_text(cr, e.text.c_str());
}

// Top right: the series with points, then the labelled lines.
void draw_legend(cairo_t* cr, const LogLogPlot& plot) {
  std::vector<LegendEntry> entries;
  for (const PlotSeries& s : plot.series)
    if (!s.x.empty()) entries.push_back({s.label, s.colour, s.squares ? 1 : 0});
  for (const ReferenceLine& l : plot.lines)
    if (!l.label.empty()) entries.push_back({l.label, l.colour, 2});
  cairo_set_font_size(cr, 16);
  double lw = 0;
  for (const LegendEntry& e : entries) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr, e.text.c_str(), &ext);
    lw = std::max(lw, ext.width);
  }
  const double bx = kLeft + kPlotWidth - lw - 70, by = kTop + 12, bh = 26.0 * static_cast<double>(entries.size()) + 10;
  cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
  cairo_rectangle(cr, bx, by, lw + 60, bh);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.5, 0.5, 0.5);
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < entries.size(); ++i) draw_legend_entry(cr, entries[i], bx, by + 22 + 26.0 * static_cast<double>(i));
}

}  // namespace

void write_loglog_png(const std::filesystem::path& path, const LogLogPlot& plot) {
  const Frame f = frame_of(plot);
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, kWidth, kHeight);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  draw_axes(cr, f);
  draw_data(cr, f, plot);
  draw_labels(cr, plot);
  draw_legend(cr, plot);
  cairo_destroy(cr);
  cairo_surface_flush(surface);
  try {
    write_atomically(path, [&](const std::filesystem::path& temp) {
      const cairo_status_t status = cairo_surface_write_to_png(surface, temp.string().c_str());
      if (status != CAIRO_STATUS_SUCCESS) throw std::runtime_error(cairo_status_to_string(status));
    });
  } catch (...) {
    cairo_surface_destroy(surface);
    throw;
  }
  cairo_surface_destroy(surface);
}

}  // namespace anisometric
