// The gallery: analytic test functions chosen to stress the optimal metrics away from the
// thesis' reference function -- straight and curved interior layers of two thicknesses, a
// radially symmetric layer on a degenerate cubic background, ridges and bumps (Hessians that
// change sign), a boundary layer, the L-shape's corner singularity, a smooth oscillation, a
// multi-scale sum, and backgrounds whose m-th derivatives are degenerate (x^3: a cubic with a
// triple root; x^2 y, x y^2: double roots; a quadratic that P2 reproduces exactly).
//
// Each function is one expression (the project's parser, exact derivatives by jets) so that
// the same text drives FreeFem in bench/gallery.py: every description ends with
// "f = <expression> on <domain>" (the --domain syntax), which that script reads back.
#include <string>

#include "anisometric/adapt/loop/test_case.hpp"
#include "anisometric/expression.hpp"

namespace anisometric {

namespace {

struct GalleryEntry {
  const char* name;
  const char* summary;
  const char* expression;  // the parser's syntax, also valid FreeFem (explicit reals, parentheses)
  const char* domain;      // Domain::parse text
};

// Corner singularity: u = r^(2/3) cos(2 omega/3), omega the angle from the bisector (-1,-1)
// of the re-entrant corner, vanishing on both edges x = 0, y > 0 and y = 0, x > 0. The centre
// is moved to (d, d), d = 1e-6, inside the removed quadrant, so that every derivative is finite
// on the closed domain (|d^3 u| <= ~1e14 at the corner vertex) and atan2's cut stays outside.
constexpr const char* kCorner =
    "((x - 0.000001)^2 + (y - 0.000001)^2)^(1.0/3) * cos((2.0/3) * atan2(x - y, 0.000002 - x - y))";

constexpr GalleryEntry kGallery[] = {
    {"line-thick", "straight interior layer, thickness 0.1", "tanh((x - 0.4*y - 0.1)/0.1)", "square"},
    {"line-thin", "straight interior layer, thickness 0.02", "tanh((x - 0.4*y - 0.1)/0.02)", "square"},
    {"arc-thick", "curved (parabolic) interior layer, thickness 0.1", "tanh((y - 0.8*x^2 + 0.3)/0.1)", "square"},
    {"arc-thin-x2y", "curved interior layer, thickness 0.02, on the background x^2 y (cubic with a double root)",
     "tanh((y - 0.8*x^2 + 0.3)/0.02) + x^2*y", "square"},
    {"radial-xy2", "radially symmetric layer on the small background x y^2 (third derivatives: a double root)",
     "tanh((x^2 + y^2 - 0.25)/0.05) + 0.5*x*y^2", "square"},
    {"line-x3", "straight layer, thickness 0.05, on the background x^3 (third derivatives: a triple root)",
     "tanh((y - 0.3*x)/0.05) + x^3", "square"},
    {"layer-quadratic", "straight layer, thickness 0.03, plus a quadratic (P2 reproduces it, P1 sees a constant Hessian)",
     "tanh((x + 0.5*y - 0.2)/0.03) + 2*x^2 + x*y + y^2", "square"},
    {"ridge", "curved Gaussian ridge (the Hessian changes sign on two curves beside the crest)",
     "exp(-(((y - 0.3*sin(3*x))/0.15)^2))", "square"},
    {"bump", "anisotropic Gaussian bump (indefinite Hessian on a ring)",
     "exp(-(25*(x - 0.2)^2 + 100*(y + 0.1)^2))", "square"},
    {"boundary-layer", "exponential boundary layer at x = 0, thickness 0.02, on a smooth oscillation in y",
     "exp(-x/0.02) + 0.5*sin(3*y)", "rect:0,1,0,1"},
    {"corner-lshape", "corner singularity r^(2/3) cos(2 omega/3) at the re-entrant corner (centre 1e-6 outside)",
     kCorner, "lshape"},
    {"oscillation", "smooth oscillation sin(2 pi x) cos(3 pi y) (degenerate Hessians on its nodal lines)",
     "sin(2*pi*x)*cos(3*pi*y)", "square"},
    {"multiscale-lshape", "multi-scale sum on the L-shape: a layer of thickness 0.05, a narrow spike, an oscillation",
     "tanh((x + y)/0.05) + exp(-((x + 0.5)^2 + (y + 0.5)^2)/0.005) + 0.3*sin(4*x)*cos(3*y)", "lshape"},
};

}  // namespace

void register_gallery_test_cases(TestCaseRegistry& registry) {
  for (const GalleryEntry& g : kGallery) {
    const std::string domain = g.domain;
    registry.add({g.name, std::string(g.summary) + "; f = " + g.expression + " on " + domain,
                  [domain] { return Domain::parse(domain); },
                  std::shared_ptr<const SmoothFunction>(parse_expression(g.expression)), {}, {}});
  }
}

}  // namespace anisometric
