// `anisometric metric`: the shape matrix of one point, as JSON on stdout.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <limits>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "anisometric/adapt/app/command_line.hpp"
#include "anisometric/adapt/app/commands.hpp"
#include "anisometric/homogeneous_polynomial.hpp"
#include "anisometric/metric_field.hpp"
#include "anisometric/settings/run_settings.hpp"
#include "anisometric/shape_matrix.hpp"

namespace anisometric::cli {

namespace {

// The JSON of a shape matrix; refuses one that overflows (derivatives near 1e200, a floor near
// 1e308): the output never holds a null.
nlohmann::json shape_json(const Sym2& h) {
  const Eigen2 e = eigen(h);
  for (double v : {h.a, h.b, h.c, h.det(), e.l1, e.l2})
    if (!std::isfinite(v)) throw std::invalid_argument("the shape matrix overflows for these values (its entries or determinant are not finite)");
  nlohmann::json out;
  out["matrix"] = {{h.a, h.b}, {h.b, h.c}};
  out["eigenvalues"] = {e.l1, e.l2};
  out["det"] = h.det();
  return out;
}

// The command line as typed.
struct MetricRequest {
  std::string norm_text, derivatives_text;
  double p = 2, alpha = 0, floor = 0;
  int degree = 0;
  bool p_given = false, floor_given = false;
  bool any_orientation = defaults::any_orientation;  // W^{1,p} P1: as `adapt` and the plugin
};

void add_metric_options(CLI::App& app, MetricRequest& r, CLI::Option*& p_opt, CLI::Option*& floor_opt) {
  app.add_option("--norm", r.norm_text, "L2, Lp, H1 or W1p (L2 and H1 fix p = 2)")->required();
  p_opt = app.add_option("--p", r.p, "exponent p >= 1 of Lp / W1p (inf allowed)")->capture_default_str();
  app.add_option("--degree", r.degree, "finite element degree: 1 (P1), 2 (P2) or 3 (P3)")->required()->check(CLI::IsMember({1, 2, 3}));
  app.add_option("--derivatives", r.derivatives_text,
                 "comma-separated m-th partial derivatives v_i = d^m f / dx^(m-i) dy^i, i = 0..m\n"
                 "(m = degree + 1: 3 values for P1, 4 for P2, 5 for P3)")
      ->required();
  app.add_option("--alpha", r.alpha,
                 "anisotropy limit, cond(h) <= alpha^2 (0 = none beyond the safety net cond <= 1e12 that\n"
                 "L2-P2 and P3 need for cubics with a double root and quartics with a triple root):\n"
                 "W1p uses M^(alpha) (eq. defMAlpha); Lp uses the diameter-constrained matrix with floor\n"
                 "lambda_max/alpha^2 (P1) or mu_pi/alpha^2 (P2, P3), then the same cap")
      ->capture_default_str();
  app.add_option("--any-orientation", r.any_orientation, option_help(Program::Adapt, "any-orientation"));
  floor_opt = app.add_option("--floor", r.floor,
                             "Lp only: the thesis' absolute diameter constraint h >= floor*Id, i.e. eq. family2 (P1)\n"
                             "or h_{pi,floor} of Proposition family3 (P2, and its numerical analogue for P3);\n"
                             "excludes --alpha");
}

// The thesis' absolute diameter constraint (Lp only): eq. family2 (P1), h_{pi,floor} of
// Proposition family3 (P2), its numerical analogue (P3).
Sym2 floored_shape(const MetricRequest& r, const std::vector<double>& v) {
  if (r.alpha != 0) throw std::invalid_argument("--floor and --alpha exclude each other");
  if (!(r.floor > 0) || !std::isfinite(r.floor))
    throw std::invalid_argument(fmt::format("--floor must be > 0 and finite, got {}", r.floor));
  if (r.degree == 1) return shape_lp_p1(Quadratic::from_derivatives(v[0], v[1], v[2]), r.floor);
  if (r.degree == 2) return shape_lp_p2(Cubic::from_derivatives(v[0], v[1], v[2], v[3]), r.floor);
  return shape_lp_p3(Quartic::from_derivatives(v[0], v[1], v[2], v[3], v[4]), r.floor);
}

int print_shape(MetricRequest r) {
  double fixed_p = -1;
  const Norm norm = parse_norm(r.norm_text, &fixed_p);
  if (fixed_p > 0) {
    if (r.p_given && r.p != fixed_p) throw std::invalid_argument("--p conflicts with --norm " + r.norm_text);
    r.p = fixed_p;
  }
  MetricSpec spec{norm, r.p, r.degree, r.alpha};
  spec.any_orientation = r.any_orientation;
  spec.validate();
  const std::vector<double> v = parse_number_list(r.derivatives_text, "--derivatives");
  if (v.size() != static_cast<std::size_t>(r.degree + 2))
    throw std::invalid_argument("--derivatives: degree " + std::to_string(r.degree) + " needs " +
                                std::to_string(r.degree + 2) + " values, got " + std::to_string(v.size()));
  if (r.floor_given && norm != Norm::Lp) throw std::invalid_argument("--floor applies to the Lp norms only");
  const Sym2 h = r.floor_given ? floored_shape(r, v) : shape_matrix(spec, v);
  std::cout << shape_json(h).dump() << "\n";
  return 0;
}

}  // namespace

int run_metric_command(int argc, char** argv) {
  CLI::App app{
      "Print the shape matrix h (before equidistribution and scaling) that the optimal metric\n"
      "assigns to a point with the given m-th derivatives, as JSON:\n"
      "  {\"matrix\": [[m11, m12], [m12, m22]], \"eigenvalues\": [l1, l2], \"det\": d}\n"
      "Generators (thesis of J.-M. Mirebeau):\n"
      "  L2/Lp P1: |[pi]| (maximal ellipse in {|pi| <= 1});  L2/Lp P2: h_pi by the change of\n"
      "  variables of Lemma lemmaChgVar (h_{pi,alpha} of Proposition family3 when constrained);\n"
      "  H1/W1p P1: 4[pi]^2;  H1/W1p P2: sqrt([d_x pi]^2 + [d_y pi]^2).\n"
      "  P3 (no closed form): the largest ellipse in {|pi| <= 1} (Lp) or in {|grad pi|^2 <= 1} (W1p,\n"
      "  |grad pi|^2 <= (z^T M z)^3), numerical optimum with the floor mu/alpha^2.\n"
      "Example: anisometric metric --norm L2 --degree 2 --derivatives 6,0,-6,0   (x^3-3xy^2 -> Id)",
      "anisometric metric"};
  MetricRequest r;
  CLI::Option *p_opt = nullptr, *floor_opt = nullptr;
  add_metric_options(app, r, p_opt, floor_opt);
  try {
    app.parse(argc, argv);
    refuse_empty_values(app);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& err) {
    std::cerr << "anisometric metric: " << err.what() << "\n";
    return 2;
  }
  r.p_given = p_opt->count() > 0;
  r.floor_given = floor_opt->count() > 0;
  return run_reporting("anisometric metric", [&] { return print_shape(r); });
}

}  // namespace anisometric::cli
