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
  std::string norm_text;
  double p = 2;
  int degree = 0;
  std::string derivatives_text;
  double alpha = 0, floor = 0;
  app.add_option("--norm", norm_text, "L2, Lp, H1 or W1p (L2 and H1 fix p = 2)")->required();
  auto* p_opt = app.add_option("--p", p, "exponent p >= 1 of Lp / W1p (inf allowed)")->capture_default_str();
  app.add_option("--degree", degree, "finite element degree: 1 (P1), 2 (P2) or 3 (P3)")->required()->check(CLI::IsMember({1, 2, 3}));
  app.add_option("--derivatives", derivatives_text,
                 "comma-separated m-th partial derivatives v_i = d^m f / dx^(m-i) dy^i, i = 0..m\n"
                 "(m = degree + 1: 3 values for P1, 4 for P2, 5 for P3)")
      ->required();
  app.add_option("--alpha", alpha,
                 "anisotropy limit, cond(h) <= alpha^2 (0 = none beyond the safety net cond <= 1e12 that\n"
                 "L2-P2 and P3 need for cubics with a double root and quartics with a triple root):\n"
                 "W1p uses M^(alpha) (eq. defMAlpha); Lp uses the diameter-constrained matrix with floor\n"
                 "lambda_max/alpha^2 (P1) or mu_pi/alpha^2 (P2, P3), then the same cap")
      ->capture_default_str();
  auto* floor_opt = app.add_option("--floor", floor,
                 "Lp only: the thesis' absolute diameter constraint h >= floor*Id, i.e. eq. family2 (P1)\n"
                 "or h_{pi,floor} of Proposition family3 (P2, and its numerical analogue for P3);\n"
                 "excludes --alpha");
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
  return run_reporting("anisometric metric", [&] {
    double fixed_p = -1;
    const Norm norm = parse_norm(norm_text, &fixed_p);
    if (fixed_p > 0) {
      if (p_opt->count() && p != fixed_p) throw std::invalid_argument("--p conflicts with --norm " + norm_text);
      p = fixed_p;
    }
    MetricSpec spec{norm, p, degree, alpha};
    spec.validate();
    const std::vector<double> v = parse_number_list(derivatives_text, "--derivatives");
    if (v.size() != static_cast<std::size_t>(degree + 2))
      throw std::invalid_argument("--derivatives: degree " + std::to_string(degree) + " needs " +
                                  std::to_string(degree + 2) + " values, got " + std::to_string(v.size()));
    Sym2 h;
    if (floor_opt->count()) {
      if (norm != Norm::Lp) throw std::invalid_argument("--floor applies to the Lp norms only");
      if (alpha != 0) throw std::invalid_argument("--floor and --alpha exclude each other");
      if (!(floor > 0) || !std::isfinite(floor)) throw std::invalid_argument(fmt::format("--floor must be > 0 and finite, got {}", floor));
      if (degree == 1) h = shape_lp_p1(Quadratic::from_derivatives(v[0], v[1], v[2]), floor);
      else if (degree == 2) h = shape_lp_p2(Cubic::from_derivatives(v[0], v[1], v[2], v[3]), floor);
      else h = shape_lp_p3(Quartic::from_derivatives(v[0], v[1], v[2], v[3], v[4]), floor);
    } else {
      h = shape_matrix(spec, v);
    }
    std::cout << shape_json(h).dump() << "\n";
    return 0;
  });
}

}  // namespace anisometric::cli
