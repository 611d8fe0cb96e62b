#include "anisometric/fem/cases.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "anisometric/fem/structured_meshes.hpp"
#include "anisometric/jet.hpp"

namespace anisometric::fem {
namespace {

// A SmoothFunction given by its value only (sources are only ever evaluated).
template <class F>
class ValueFunction final : public SmoothFunction {
 public:
  explicit ValueFunction(F f) : f_(std::move(f)) {}
  Taylor3 taylor(double x, double y, int) const override {
    Taylor3 t;
    t.f = f_(x, y);
    return t;
  }

 private:
  F f_;
};
template <class F>
std::shared_ptr<const SmoothFunction> value_function(F f) {
  return std::make_shared<ValueFunction<F>>(std::move(f));
}

// X(s) = s - (e^{(s-1)/eps} - e^{-1/eps}) / (1 - e^{-1/eps}) and its derivatives.
struct Layer1d {
  double eps;
  double e0, scale;  // e^{-1/eps}, 1/(1 - e0)
  explicit Layer1d(double e) : eps(e), e0(std::exp(-1 / e)), scale(1 / (1 - std::exp(-1 / e))) {}
  std::array<double, 4> derivatives(double s) const {
    const double E = std::exp((s - 1) / eps) * scale;
    return {s - E + e0 * scale, 1 - E / eps, -E / (eps * eps), -E / (eps * eps * eps)};
  }
};

class BoundaryLayerSolution final : public SmoothFunction {
 public:
  explicit BoundaryLayerSolution(double eps) : x_(eps) {}
  Taylor3 taylor(double x, double y, int) const override {
    const auto a = x_.derivatives(x), b = x_.derivatives(y);
    Taylor3 t;
    t.f = a[0] * b[0];
    t.d1 = {a[1] * b[0], a[0] * b[1]};
    t.d2 = {a[2] * b[0], a[1] * b[1], a[0] * b[2]};
    t.d3 = {a[3] * b[0], a[2] * b[1], a[1] * b[2], a[0] * b[3]};
    return t;
  }

 private:
  Layer1d x_;
};

// u = Im(z^alpha) with the branch theta in [0, 2 pi): d^{a+b} u / dx^a dy^b = Im(i^b g^{(a+b)}(z)),
// g^{(n)}(z) = alpha (alpha-1) ... (alpha-n+1) z^{alpha-n}.
class CornerSolution final : public SmoothFunction {
 public:
  explicit CornerSolution(double alpha) : alpha_(alpha) {}
  Taylor3 taylor(double x, double y, int order) const override {
    Taylor3 t;
    const double r = std::hypot(x, y);
    if (r == 0) return t;
    double theta = std::atan2(y, x);
    if (theta < 0) theta += 2 * std::numbers::pi;
    auto power = [&](double beta) { return std::polar(std::pow(r, beta), beta * theta); };
    const std::complex<double> I(0, 1);
    t.f = power(alpha_).imag();
    if (order >= 1) {
      const auto g1 = alpha_ * power(alpha_ - 1);
      t.d1 = {g1.imag(), (I * g1).imag()};
    }
    if (order >= 2) {
      const auto g2 = alpha_ * (alpha_ - 1) * power(alpha_ - 2);
      t.d2 = {g2.imag(), (I * g2).imag(), (I * I * g2).imag()};
    }
    if (order >= 3) {
      const auto g3 = alpha_ * (alpha_ - 1) * (alpha_ - 2) * power(alpha_ - 3);
      t.d3 = {g3.imag(), (I * g3).imag(), (I * I * g3).imag(), (I * I * I * g3).imag()};
    }
    return t;
  }

 private:
  double alpha_;
};

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

int square_cells(int triangles, double fraction_kept) {
  // 2 n^2 fraction_kept ~ triangles
  return std::max(1, static_cast<int>(std::lround(std::sqrt(triangles / (2 * fraction_kept)))));
}

class ManufacturedSource final : public SmoothFunction {
 public:
  ManufacturedSource(std::shared_ptr<const SmoothFunction> u, const PdeCoefficients& pde) : u_(std::move(u)), pde_(pde) {}
  Taylor3 taylor(double x, double y, int) const override {
    const Taylor3 d = u_->taylor(x, y, 2);
    Taylor3 t;
    t.f = -pde_.eps * (d.d2[0] + d.d2[2]);
    if (pde_.kind == PdeKind::ConvectionDiffusion) t.f += pde_.b.x * d.d1[0] + pde_.b.y * d.d1[1];
    return t;
  }

 private:
  std::shared_ptr<const SmoothFunction> u_;
  PdeCoefficients pde_;
};

}  // namespace

std::shared_ptr<const SmoothFunction> manufactured_source(std::shared_ptr<const SmoothFunction> u, const PdeCoefficients& pde) {
  if (!u) throw std::invalid_argument("manufactured_source: no solution given");
  return std::make_shared<ManufacturedSource>(std::move(u), pde);
}

PdeProblem manufactured_problem(std::shared_ptr<const SmoothFunction> u, const PdeCoefficients& pde, EdgePredicate neumann) {
  PdeProblem p;
  p.pde = pde;
  p.source = manufactured_source(u, pde);
  p.bc.dirichlet = u;
  p.bc.neumann = u;
  p.bc.is_neumann = std::move(neumann);
  return p;
}

std::shared_ptr<const SmoothFunction> interior_layer_solution(double delta) {
  if (!(delta > 0)) throw std::invalid_argument("interior_layer: delta must be positive");
  auto f = make_analytic([delta](auto x, auto y) {
    using std::sin;
    using std::tanh;
    return tanh((2 * x - sin(5 * y)) / delta);
  });
  return std::shared_ptr<const SmoothFunction>(std::move(f));
}

std::shared_ptr<const SmoothFunction> boundary_layer_solution(double eps) {
  if (!(eps > 0)) throw std::invalid_argument("boundary_layer: eps must be positive");
  return std::make_shared<BoundaryLayerSolution>(eps);
}

std::shared_ptr<const SmoothFunction> l_shape_solution() { return std::make_shared<CornerSolution>(2.0 / 3.0); }

PdeCase interior_layer_case(double delta) {
  PdeCase c;
  c.name = "interior_layer";
  c.description = "-Laplace u = f on [-1,1]^2, u = tanh((2x - sin 5y)/delta), delta = " + short_number(delta) +
                  ", Dirichlet boundary (P1/P2/P3, CHOLMOD)";
  c.domain = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  c.exact = interior_layer_solution(delta);
  c.problem.pde.kind = PdeKind::Poisson;
  c.problem.pde.eps = 1;
  // -Laplace tanh(s) = 2 t (1 - t^2) |grad s|^2 - (1 - t^2) Laplace s, s = (2x - sin 5y)/delta
  c.problem.source = value_function([delta](double x, double y) {
    const double t = std::tanh((2 * x - std::sin(5 * y)) / delta), q = 1 - t * t;
    const double c5 = std::cos(5 * y), s5 = std::sin(5 * y);
    return 2 * t * q * (4 + 25 * c5 * c5) / (delta * delta) - q * 25 * s5 / delta;
  });
  c.problem.bc.dirichlet = c.exact;
  return c;
}

PdeCase boundary_layer_case(double eps) {
  PdeCase c;
  c.name = "boundary_layer";
  c.description = "-eps Laplace u + (1,1).grad u = f on [0,1]^2, eps = " + short_number(eps) +
                  ", u = X(x)X(y) with exponential layers at x = 1, y = 1, u = 0 on the boundary (P1/P2/P3, SUPG, UMFPACK)";
  c.domain = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  c.exact = boundary_layer_solution(eps);
  c.problem.pde.kind = PdeKind::ConvectionDiffusion;
  c.problem.pde.eps = eps;
  c.problem.pde.b = {1, 1};
  c.problem.pde.stabilisation = Stabilisation::SUPG;
  const Layer1d layer(eps);
  c.problem.source = value_function([layer](double x, double y) { return layer.derivatives(x)[0] + layer.derivatives(y)[0]; });
  c.problem.bc.dirichlet = c.exact;
  return c;
}

PdeCase l_shape_case() {
  PdeCase c;
  c.name = "l_shape";
  c.description = "-Laplace u = 0 on (-1,1)^2 minus [0,1)x(-1,0], u = r^(2/3) sin(2 theta/3), Dirichlet boundary";
  c.domain = {{-1, -1}, {0, -1}, {0, 0}, {1, 0}, {1, 1}, {-1, 1}};
  c.exact = l_shape_solution();
  c.problem.pde.kind = PdeKind::Poisson;
  c.problem.pde.eps = 1;
  c.problem.source = nullptr;  // f = 0
  c.problem.bc.dirichlet = c.exact;
  return c;
}

TriangleMesh PdeCase::uniform_mesh(int triangles) const {
  if (triangles < 1) throw std::invalid_argument("uniform_mesh: the number of triangles must be positive");
  if (name == "l_shape") {
    // 6 n^2 triangles
    const int n = std::max(1, static_cast<int>(std::lround(std::sqrt(triangles / 6.0))));
    return structured_l_shape(n);
  }
  if (domain.size() != 4) throw std::invalid_argument("uniform_mesh: case " + name + " has no structured mesh");
  double x0 = domain[0].x, x1 = domain[0].x, y0 = domain[0].y, y1 = domain[0].y;
  for (const Vec2& p : domain) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  const int n = square_cells(triangles, 1.0);
  return structured_rectangle(x0, x1, y0, y1, n, n);
}

std::vector<PdeCase> pde_cases() { return {interior_layer_case(), boundary_layer_case(), l_shape_case()}; }

PdeCase pde_case(const std::string& name) {
  std::string known;
  for (PdeCase& c : pde_cases()) {
    if (c.name == name) return c;
    known += (known.empty() ? "" : ", ") + c.name;
  }
  throw std::invalid_argument("unknown PDE case '" + name + "' (known: " + known + ")");
}

}  // namespace anisometric::fem
