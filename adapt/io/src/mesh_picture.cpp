#include "anisometric/adapt/io/mesh_picture.hpp"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "anisometric/adapt/io/atomic_file.hpp"

namespace anisometric {

namespace {
// A perceptually ordered map (viridis, sampled at 9 points, linearly interpolated).
std::array<double, 3> colour(double t) {
  static const double v[9][3] = {{0.267, 0.005, 0.329}, {0.282, 0.140, 0.458}, {0.253, 0.265, 0.530},
                                 {0.206, 0.372, 0.553}, {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551},
                                 {0.135, 0.659, 0.518}, {0.478, 0.821, 0.318}, {0.993, 0.906, 0.144}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 8;
  const int i = std::min(7, static_cast<int>(t));
  const double s = t - i;
  return {v[i][0] * (1 - s) + v[i + 1][0] * s, v[i][1] * (1 - s) + v[i + 1][1] * s, v[i][2] * (1 - s) + v[i + 1][2] * s};
}
}  // namespace

namespace {

// Where the mesh goes on the picture: its bounding box scaled to the width, the title above,
// the colour bar below.
struct Layout {
  double x0 = INFINITY, y0 = INFINITY, scale = 1;
  double margin = 24, top = 24, bar = 0, draw_w = 0, draw_h = 0;
  int width = 0, height = 0;
  double X(double x) const { return margin + (x - x0) * scale; }
  double Y(double y) const { return top + draw_h - (y - y0) * scale; }
};

Layout layout_of(const TriangleMesh& mesh, bool has_values, const PictureOptions& options) {
  Layout l;
  double x1 = -INFINITY, y1 = -INFINITY;
  for (Vec2 p : mesh.vertices) l.x0 = std::min(l.x0, p.x), x1 = std::max(x1, p.x), l.y0 = std::min(l.y0, p.y), y1 = std::max(y1, p.y);
  l.top = options.title.empty() ? l.margin : 56;
  l.bar = has_values ? 70 : 0;
  l.draw_w = options.width - 2 * l.margin;
  l.scale = l.draw_w / std::max(x1 - l.x0, 1e-300);
  l.draw_h = std::min((y1 - l.y0) * l.scale, 4.0 * l.draw_w);
  l.width = options.width;
  l.height = static_cast<int>(l.top + l.draw_h + l.margin + l.bar);
  return l;
}

// The colour range, robust: the 1st to the 99th percentile of the (log) values.
struct ColourScale {
  double vmin = 0, vmax = 1;
  bool log_scale = false;
  double operator()(double a) const {
    if (log_scale) a = a > 0 ? std::log10(a) : vmin;
    return (a - vmin) / (vmax - vmin);
  }
};

ColourScale colour_scale(std::span<const double> values, bool log_scale) {
  ColourScale c;
  c.log_scale = log_scale;
  std::vector<double> s;
  for (double a : values)
    if (std::isfinite(a) && (!log_scale || a > 0)) s.push_back(log_scale ? std::log10(a) : a);
  if (s.empty()) return c;
  std::sort(s.begin(), s.end());
  c.vmin = s[s.size() / 100];
  c.vmax = s[s.size() - 1 - s.size() / 100];
  if (!(c.vmax > c.vmin)) c.vmax = c.vmin + 1;
  return c;
}

// Each triangle filled; thin edges, fainter where triangles are thin on screen so dense
// layers stay readable (or, with no edges, a hairline of the fill colour hiding the seams).
void draw_triangles(cairo_t* cr, const TriangleMesh& mesh, std::span<const double> values, const ColourScale& cs,
                    const Layout& l, bool draw_edges) {
  const double px_per_triangle = l.draw_w * l.draw_h / static_cast<double>(mesh.num_triangles());
  const bool edges = draw_edges && px_per_triangle > 6;
  const double lw = std::clamp(0.08 * std::sqrt(px_per_triangle), 0.25, 1.0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  if (mesh.num_triangles() > 20000) cairo_set_antialias(cr, CAIRO_ANTIALIAS_FAST);
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec2 a = mesh.vertices[static_cast<std::size_t>(tri[0])], b = mesh.vertices[static_cast<std::size_t>(tri[1])],
               c = mesh.vertices[static_cast<std::size_t>(tri[2])];
    cairo_move_to(cr, l.X(a.x), l.Y(a.y));
    cairo_line_to(cr, l.X(b.x), l.Y(b.y));
    cairo_line_to(cr, l.X(c.x), l.Y(c.y));
    cairo_close_path(cr);
    const auto fill = values.empty() ? std::array<double, 3>{0.80, 0.86, 0.95} : colour(cs(values[t]));
    cairo_set_source_rgb(cr, fill[0], fill[1], fill[2]);
    cairo_fill_preserve(cr);
    if (!edges) {
      cairo_set_line_width(cr, 0.5);
      cairo_stroke(cr);
      continue;
    }
    const double longest = std::max({std::hypot(b.x - a.x, b.y - a.y), std::hypot(c.x - b.x, c.y - b.y),
                                     std::hypot(a.x - c.x, a.y - c.y)}) * l.scale;
    const double altitude = 2 * mesh.area(t) * l.scale * l.scale / std::max(longest, 1e-300);
    cairo_set_source_rgba(cr, 0.02, 0.02, 0.06, std::clamp(altitude / 6.0, 0.12, 0.7));
    cairo_set_line_width(cr, std::clamp(altitude / 10.0, 0.3, lw));
    cairo_stroke(cr);
  }
}

void draw_colour_bar(cairo_t* cr, const ColourScale& cs, const Layout& l, const std::string& caption) {
  const double by = l.top + l.draw_h + l.margin, bw = l.draw_w * 0.6, bx = l.margin;
  for (int i = 0; i < 256; ++i) {
    const auto c = colour(i / 255.0);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_rectangle(cr, bx + bw * i / 256.0, by, bw / 256.0 + 0.5, 18);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, 15);
  auto label = [&](double a) { return cs.log_scale ? fmt::format("1e{:.2g}", a) : fmt::format("{:.3g}", a); };
  cairo_move_to(cr, bx, by + 38);
  cairo_show_text(cr, label(cs.vmin).c_str());
  const std::string hi = label(cs.vmax);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, hi.c_str(), &ext);
  cairo_move_to(cr, bx + bw - ext.width, by + 38);
  cairo_show_text(cr, hi.c_str());
  cairo_move_to(cr, bx + bw + 16, by + 14);
  cairo_show_text(cr, caption.c_str());
  cairo_move_to(cr, bx + bw + 16, by + 34);
  cairo_show_text(cr, "(scale: 1st to 99th percentile)");
}

void write_png(cairo_surface_t* surface, const std::filesystem::path& path) {
  write_atomically(path, [&](const std::filesystem::path& temp) {
    const cairo_status_t st = cairo_surface_write_to_png(surface, temp.c_str());
    if (st != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error(fmt::format("cannot write '{}': {}", path.string(), cairo_status_to_string(st)));
  });
}

}  // namespace

void write_mesh_png(const std::filesystem::path& path, const TriangleMesh& mesh, std::span<const double> values,
                    const PictureOptions& options) {
  if (mesh.triangles.empty()) throw std::invalid_argument("picture: empty mesh");
  if (!values.empty() && values.size() != mesh.num_triangles())
    throw std::invalid_argument("picture: one value per triangle expected");
  const Layout l = layout_of(mesh, !values.empty(), options);
  const ColourScale cs = colour_scale(values, options.log_scale);
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, l.width, l.height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  draw_triangles(cr, mesh, values, cs, l, options.draw_edges);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_source_rgb(cr, 0, 0, 0);
  if (!options.title.empty()) {
    cairo_set_font_size(cr, 22);
    cairo_move_to(cr, l.margin, 36);
    cairo_show_text(cr, options.title.c_str());
  }
  if (!values.empty()) draw_colour_bar(cr, cs, l, options.value_label);
  cairo_destroy(cr);
  cairo_surface_flush(surface);
  try {
    write_png(surface, path);
  } catch (...) {
    cairo_surface_destroy(surface);
    throw;
  }
  cairo_surface_destroy(surface);
}

}  // namespace anisometric
