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

void write_mesh_png(const std::filesystem::path& path, const TriangleMesh& mesh, std::span<const double> values,
                    const PictureOptions& options) {
  if (mesh.triangles.empty()) throw std::invalid_argument("picture: empty mesh");
  if (!values.empty() && values.size() != mesh.num_triangles())
    throw std::invalid_argument("picture: one value per triangle expected");
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (Vec2 p : mesh.vertices) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  const double margin = 24, top = options.title.empty() ? margin : 56, bar = values.empty() ? 0 : 70;
  const double draw_w = options.width - 2 * margin;
  const double scale = draw_w / std::max(x1 - x0, 1e-300);
  const double draw_h = std::min((y1 - y0) * scale, 4.0 * draw_w);
  const int width = options.width, height = static_cast<int>(top + draw_h + margin + bar);
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  auto X = [&](double x) { return margin + (x - x0) * scale; };
  auto Y = [&](double y) { return top + draw_h - (y - y0) * scale; };

  // colour range (robust: 1st..99th percentile)
  std::vector<double> v(values.begin(), values.end());
  double vmin = 0, vmax = 1;
  if (!v.empty()) {
    std::vector<double> s;
    for (double a : v)
      if (std::isfinite(a) && (!options.log_scale || a > 0)) s.push_back(options.log_scale ? std::log10(a) : a);
    if (!s.empty()) {
      std::sort(s.begin(), s.end());
      vmin = s[s.size() / 100];
      vmax = s[s.size() - 1 - s.size() / 100];
      if (!(vmax > vmin)) vmax = vmin + 1;
    }
  }
  auto normalised = [&](double a) {
    if (options.log_scale) a = a > 0 ? std::log10(a) : vmin;
    return (a - vmin) / (vmax - vmin);
  };
  const double px_per_triangle = draw_w * draw_h / static_cast<double>(mesh.num_triangles());
  const bool edges = options.draw_edges && px_per_triangle > 6;
  const double lw = std::clamp(0.08 * std::sqrt(px_per_triangle), 0.25, 1.0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  if (mesh.num_triangles() > 20000) cairo_set_antialias(cr, CAIRO_ANTIALIAS_FAST);
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const Vec2 p = mesh.vertices[static_cast<std::size_t>(tri[static_cast<std::size_t>(k)])];
      k == 0 ? cairo_move_to(cr, X(p.x), Y(p.y)) : cairo_line_to(cr, X(p.x), Y(p.y));
    }
    cairo_close_path(cr);
    const auto c = v.empty() ? std::array<double, 3>{0.80, 0.86, 0.95} : colour(normalised(v[t]));
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    if (edges) {
      // thin edges, fainter where triangles are thin on screen so dense layers stay readable
      const Vec2 a = mesh.vertices[static_cast<std::size_t>(tri[0])], b = mesh.vertices[static_cast<std::size_t>(tri[1])],
                 c = mesh.vertices[static_cast<std::size_t>(tri[2])];
      const double longest = std::max({std::hypot(b.x - a.x, b.y - a.y), std::hypot(c.x - b.x, c.y - b.y),
                                       std::hypot(a.x - c.x, a.y - c.y)}) * scale;
      const double altitude = 2 * mesh.area(t) * scale * scale / std::max(longest, 1e-300);
      const double alpha = std::clamp(altitude / 6.0, 0.12, 0.7);
      cairo_fill_preserve(cr);
      cairo_set_source_rgba(cr, 0.02, 0.02, 0.06, alpha);
      cairo_set_line_width(cr, std::clamp(altitude / 10.0, 0.3, lw));
      cairo_stroke(cr);
    } else {
      // hairline of the same colour hides the seams between filled triangles
      cairo_fill_preserve(cr);
      cairo_set_line_width(cr, 0.5);
      cairo_stroke(cr);
    }
  }
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_source_rgb(cr, 0, 0, 0);
  if (!options.title.empty()) {
    cairo_set_font_size(cr, 22);
    cairo_move_to(cr, margin, 36);
    cairo_show_text(cr, options.title.c_str());
  }
  if (!v.empty()) {
    const double by = top + draw_h + margin, bw = draw_w * 0.6, bx = margin;
    for (int i = 0; i < 256; ++i) {
      const auto c = colour(i / 255.0);
      cairo_set_source_rgb(cr, c[0], c[1], c[2]);
      cairo_rectangle(cr, bx + bw * i / 256.0, by, bw / 256.0 + 0.5, 18);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_font_size(cr, 15);
    auto label = [&](double a) { return options.log_scale ? fmt::format("1e{:.2g}", a) : fmt::format("{:.3g}", a); };
    cairo_move_to(cr, bx, by + 38);
    cairo_show_text(cr, label(vmin).c_str());
    const std::string hi = label(vmax);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, hi.c_str(), &ext);
    cairo_move_to(cr, bx + bw - ext.width, by + 38);
    cairo_show_text(cr, hi.c_str());
    cairo_move_to(cr, bx + bw + 16, by + 14);
    cairo_show_text(cr, options.value_label.c_str());
    cairo_move_to(cr, bx + bw + 16, by + 34);
    cairo_show_text(cr, "(scale: 1st to 99th percentile)");
  }
  cairo_destroy(cr);
  cairo_surface_flush(surface);
  write_atomically(path, [&](const std::filesystem::path& temp) {
    const cairo_status_t st = cairo_surface_write_to_png(surface, temp.c_str());
    if (st != CAIRO_STATUS_SUCCESS) {
      cairo_surface_destroy(surface);
      throw std::runtime_error(fmt::format("cannot write '{}': {}", path.string(), cairo_status_to_string(st)));
    }
  });
  cairo_surface_destroy(surface);
}

}  // namespace anisometric
