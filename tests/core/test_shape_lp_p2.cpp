// L^p P2 shape matrices: Proposition propEllipseMax (parts 2-3), Lemma lemmaChgVar and the
// diameter-constrained family of Proposition family3, checked against reference values,
// invariances, inclusion/contact and a brute-force search of the optimisation problem.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "anisometric/detail/cubic_shape.hpp"
#include "anisometric/shape_matrix.hpp"

using namespace anisometric;

namespace {

std::mt19937 rng(20260);
double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
Cubic random_cubic() { return {uniform(-3, 3), uniform(-3, 3), uniform(-3, 3), uniform(-3, 3)}; }
Cubic random_cubic_with_disc(int sign) {
  for (;;) {
    const Cubic pi = random_cubic();
    if (pi.disc() * sign > 1e-2) return pi;
  }
}
Mat2 random_invertible() {
  for (;;) {
    const Mat2 m{uniform(-2, 2), uniform(-2, 2), uniform(-2, 2), uniform(-2, 2)};
    if (std::fabs(m.det()) > 0.3) return m;
  }
}
double norm1(const Sym2& h) { return std::fabs(h.a) + std::fabs(h.b) + std::fabs(h.c); }
double rel_diff(const Sym2& p, const Sym2& q) { return norm1(p - q) / std::fmax(norm1(p), norm1(q)); }

double ratio(const Sym2& h, const Cubic& pi, double t) {
  const double x = std::cos(t), y = std::sin(t);
  const double w = std::cbrt(pi(x, y) * pi(x, y));
  return h.quad(x, y) / w;
}

// min over directions of z^T h z / |pi(z)|^(2/3): 2000 directions, then golden-section refinement
// around the best one (so that contact is measured to ~1e-12, not to the grid spacing).
double min_ratio(const Sym2& h, const Cubic& pi) {
  const int n = 2000;
  double best = HUGE_VAL, bt = 0;
  for (int i = 0; i < n; ++i) {
    const double t = M_PI * i / n;
    const double r = ratio(h, pi, t);
    if (r < best) best = r, bt = t;
  }
  double a = bt - M_PI / n, b = bt + M_PI / n;
  const double gr = 0.5 * (std::sqrt(5.0) - 1);
  for (int it = 0; it < 80; ++it) {
    const double c = b - gr * (b - a), d = a + gr * (b - a);
    if (ratio(h, pi, c) < ratio(h, pi, d))
      b = d;
    else
      a = c;
  }
  return std::fmin(best, ratio(h, pi, 0.5 * (a + b)));
}

// Brute force for min det H s.t. z^T H z >= |pi(z)|^(2/3) (dense directions) and H >= alpha Id:
// H = R(theta) diag(l1, l2) R(theta)^T; for given (theta, l2) the least admissible l1 is explicit.
// Global grid on (theta, log l2), then Nelder-Mead. Returns det H (the area is pi / sqrt(det H)).
struct Brute {
  std::vector<double> cs, sn, w;
  double alpha;
  Cubic pi_;
  Brute(const Cubic& pi, double alpha_, int n) : alpha(alpha_), pi_(pi) {
    for (int i = 0; i < n; ++i) {
      const double t = M_PI * (i + 0.5) / n;
      cs.push_back(std::cos(t)), sn.push_back(std::sin(t));
      const double v = pi(cs.back(), sn.back());
      w.push_back(std::cbrt(v * v));
    }
  }
  double det(double theta, double l2) const {
    if (l2 < alpha) return HUGE_VAL;
    const double c = std::cos(theta), s = std::sin(theta);
    double l1 = alpha;
    for (size_t i = 0; i < w.size(); ++i) {
      const double c1 = c * cs[i] + s * sn[i], c2 = -s * cs[i] + c * sn[i];
      const double need = w[i] - l2 * c2 * c2;
      if (need <= 0) continue;
      if (c1 * c1 < 1e-300) return HUGE_VAL;
      l1 = std::fmax(l1, need / (c1 * c1));
    }
    // directions very close to v1, which the grid cannot resolve when l2 is large
    for (double dl : {1e-7, 1e-6, 1e-5, 1e-4, 3e-4, 1e-3}) {
      for (double sg : {-1.0, 1.0}) {
        const double x = c - sg * dl * s, y = s + sg * dl * c, nn = x * x + y * y;
        const double v = pi_(x, y) / (nn * std::sqrt(nn));
        const double need = std::cbrt(v * v) - l2 * dl * dl / nn;
        if (need > 0) l1 = std::fmax(l1, need * nn);
      }
    }
    return l1 * l2;
  }
  // least admissible l1 from the continuous constraint: grid maxima refined by golden section
  double det_exact(double theta, double l2) const {
    if (l2 < alpha) return HUGE_VAL;
    const double c = std::cos(theta), s = std::sin(theta);
    auto need_at = [&](double t) {
      const double x = std::cos(t), y = std::sin(t), v = pi_(x, y);
      const double c1 = c * x + s * y, c2 = -s * x + c * y;
      return (std::cbrt(v * v) - l2 * c2 * c2) / (c1 * c1);
    };
    const int n = int(w.size());
    std::vector<double> r(n);
    for (int i = 0; i < n; ++i) {
      const double t = M_PI * (i + 0.5) / n;
      r[i] = need_at(t);
    }
    double l1 = std::fmax(alpha, det(theta, l2) / l2);
    for (int i = 0; i < n; ++i) {
      const double rp = r[(i + n - 1) % n], rn = r[(i + 1) % n];
      if (!(r[i] >= rp && r[i] >= rn) || r[i] < 0.5 * l1) continue;
      double a = M_PI * (i - 0.5) / n, b = M_PI * (i + 1.5) / n;
      const double gr = 0.5 * (std::sqrt(5.0) - 1);
      for (int it = 0; it < 60; ++it) {
        const double x1 = b - gr * (b - a), x2 = a + gr * (b - a);
        if (need_at(x1) > need_at(x2))
          b = x2;
        else
          a = x1;
      }
      l1 = std::fmax(l1, need_at(0.5 * (a + b)));
    }
    return l1 * l2;
  }
};

// Starting points: the best point of a global grid on (theta, log l2), and perturbations of
// `guess` (the tested answer). Nelder-Mead from each; the final points are re-evaluated with
// the continuous constraint, so the returned det is that of an admissible ellipse.
double brute_min_det(const Cubic& pi, double alpha, double mu, const Sym2& guess) {
  const Brute coarse(pi, alpha, 360), fine(pi, alpha, 8000);
  const double lmu = std::log(mu);
  std::vector<std::pair<double, double>> starts;
  {
    double bt = 0, bl = 0, best = HUGE_VAL;
    for (int i = 0; i < 180; ++i)
      for (int j = 0; j <= 80; ++j) {
        const double th = M_PI * i / 180, l2 = std::fmax(std::exp(lmu + std::log(1e4) * (j / 40.0 - 1)), alpha);
        const double v = coarse.det(th, l2);
        if (v < best) best = v, bt = th, bl = std::log(l2);
      }
    starts.push_back({bt, bl});
    const Eigen2 e = eigen(guess);
    const double th = std::atan2(-e.cs, e.sn);  // v2 = eigenvector of l1, so v1 is the other one
    for (int k = 0; k < 2; ++k)
      starts.push_back({th + uniform(-0.05, 0.05), std::log(std::fmax(e.l1 * uniform(0.9, 1.1), alpha))});
  }
  auto f = [&](double th, double ll) {
    if (std::fabs(ll - lmu) > 30) return HUGE_VAL;
    return fine.det(th, std::exp(ll));
  };
  double result = HUGE_VAL;
  if (alpha > 0) {  // 1-D search with the diameter constraint active (l2 = alpha): regimes 2, 3
    const int n = 1800;
    double bt = 0, best = HUGE_VAL;
    for (int i = 0; i < n; ++i) {
      const double v = fine.det(M_PI * i / n, alpha);
      if (v < best) best = v, bt = M_PI * i / n;
    }
    double a = bt - M_PI / n, b = bt + M_PI / n;
    const double gr = 0.5 * (std::sqrt(5.0) - 1);
    for (int it = 0; it < 60; ++it) {
      const double x1 = b - gr * (b - a), x2 = a + gr * (b - a);
      if (fine.det(x1, alpha) < fine.det(x2, alpha))
        b = x2;
      else
        a = x1;
    }
    result = fine.det_exact(0.5 * (a + b), alpha);
  }
  for (auto [bt, bl] : starts) {
    for (int restart = 0; restart < 2; ++restart) {
      double px[3] = {bt, bt + 0.01, bt}, py[3] = {bl, bl, bl + 0.05};
      double fv[3];
      for (int k = 0; k < 3; ++k) fv[k] = f(px[k], py[k]);
      for (int it = 0; it < 300; ++it) {
        int o[3] = {0, 1, 2};
        std::sort(o, o + 3, [&](int a, int b) { return fv[a] < fv[b]; });
        const int lo = o[0], mid = o[1], hi = o[2];
        const double cx = 0.5 * (px[lo] + px[mid]), cy = 0.5 * (py[lo] + py[mid]);
        const double rx = 2 * cx - px[hi], ry = 2 * cy - py[hi], fr = f(rx, ry);
        if (fr < fv[lo]) {
          const double ex = 3 * cx - 2 * px[hi], ey = 3 * cy - 2 * py[hi], fe = f(ex, ey);
          if (fe < fr)
            px[hi] = ex, py[hi] = ey, fv[hi] = fe;
          else
            px[hi] = rx, py[hi] = ry, fv[hi] = fr;
        } else if (fr < fv[mid]) {
          px[hi] = rx, py[hi] = ry, fv[hi] = fr;
        } else {
          const double kx = 0.5 * (cx + px[hi]), ky = 0.5 * (cy + py[hi]), fk = f(kx, ky);
          if (fk < fv[hi]) {
            px[hi] = kx, py[hi] = ky, fv[hi] = fk;
          } else {
            for (int k : {mid, hi}) {
              px[k] = 0.5 * (px[k] + px[lo]), py[k] = 0.5 * (py[k] + py[lo]);
              fv[k] = f(px[k], py[k]);
            }
          }
        }
        if (std::fabs(px[hi] - px[lo]) + std::fabs(py[hi] - py[lo]) < 1e-12) break;
      }
      const int lo = int(std::min_element(fv, fv + 3) - fv);
      bt = px[lo], bl = py[lo];
    }
    result = std::fmin(result, fine.det_exact(bt, std::exp(bl)));
  }
  return result;
}

// Regimes 2 and 3 have lambda_min(H) = alpha: a 1-D search over the orientation, l2 = alpha.
double brute_1d(const Cubic& pi, double alpha) {
  const Brute fine(pi, alpha, 4000);
  const int n = 720;
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = fine.det(M_PI * i / n, alpha);
  double result = HUGE_VAL;
  const double vmin = *std::min_element(v.begin(), v.end());
  for (int i = 0; i < n; ++i) {  // refine every grid local minimum near the best value
    if (!(v[i] <= v[(i + 1) % n] && v[i] <= v[(i + n - 1) % n]) || v[i] > 1.05 * vmin) continue;
    double a = M_PI * (i - 1) / n, b = M_PI * (i + 1) / n;
    const double gr = 0.5 * (std::sqrt(5.0) - 1);
    for (int it = 0; it < 50; ++it) {  // on the continuous constraint: the minimum is a kink
      const double x1 = b - gr * (b - a), x2 = a + gr * (b - a);
      if (fine.det_exact(x1, alpha) < fine.det_exact(x2, alpha))
        b = x2;
      else
        a = x1;
    }
    result = std::fmin(result, fine.det_exact(0.5 * (a + b), alpha));
  }
  return result;
}

double mu_of(const Cubic& pi) { return largest_inscribed_disc(pi); }

// alpha_pi by bisection on the regime (2 above, 3 or 4 below)
double alpha_pi_of(const Cubic& pi, double mu, double beta) {
  double lo = beta, hi = mu;
  for (int it = 0; it < 60; ++it) {
    const double m = 0.5 * (lo + hi);
    if (detail::shape_lp_p2_detail(pi, m).regime == 2)
      hi = m;
    else
      lo = m;
  }
  return hi;
}

// tol: relative tolerance of the inclusion; H >= alpha Id is checked up to rounding of H's entries
void check_constrained_properties(const Cubic& pi, double alpha, const Sym2& h, double tol = 1e-9) {
  REQUIRE(h.finite());
  const Eigen2 e = eigen(h);
  CHECK(e.l2 >= alpha * (1 - 1e-9) - 1e-13 * e.l1);  // H >= alpha Id
  const double r = min_ratio(h, pi);
  CHECK(r >= 1 - tol);  // inclusion E in Lambda_pi
  // contact: with the boundary of Lambda_pi, or the diameter constraint is active
  const bool touches_pi = r <= 1 + 1e-6, touches_alpha = e.l2 <= alpha * (1 + 1e-9) + 1e-13 * e.l1;
  CHECK((touches_pi || touches_alpha));
}

}  // namespace

TEST_CASE("shape_lp_p2: reference cubics x^3 -+ 3xy^2") {
  const Sym2 h1 = shape_lp_p2(Cubic{1, 0, -1, 0});
  CHECK(rel_diff(h1, Sym2::identity()) < 1e-14);
  const Sym2 h2 = shape_lp_p2(Cubic{1, 0, 1, 0});
  CHECK(rel_diff(h2, Sym2::identity(std::cbrt(2.0))) < 1e-14);
  // change of variables of Lemma lemmaChgVar for the references: a rotation (resp. the identity)
  for (int s : {-1, 1}) {
    const Cubic ref{1, 0, double(s), 0};
    const Cubic back = ref.compose(change_of_variables(ref));
    CHECK(std::fabs(back.a - 1) < 1e-14);
    CHECK(std::fabs(back.b) < 1e-14);
    CHECK(std::fabs(back.c - s) < 1e-14);
    CHECK(std::fabs(back.d) < 1e-14);
  }
}

TEST_CASE("shape_lp_p2: change of variables, determinant and closed form") {
  for (int i = 0; i < 400; ++i) {
    const int sign = (i % 2) ? 1 : -1;
    const Cubic pi = random_cubic_with_disc(sign);
    const Mat2 phi = change_of_variables(pi);
    const Cubic r = pi.compose(phi);
    const double sc = 1e-12 * (1 + std::fabs(pi.a) + std::fabs(pi.b) + std::fabs(pi.c) + std::fabs(pi.d));
    CHECK(std::fabs(r.a - 1) < 1e-11);
    CHECK(std::fabs(r.b) < 1e-11);
    CHECK(std::fabs(r.c - sign * -1.0) < 1e-11);  // x^3 - 3xy^2 (disc > 0), x^3 + 3xy^2 (disc < 0)
    CHECK(std::fabs(r.d) < 1e-11);
    (void)sc;
    const Sym2 h = shape_lp_p2(pi);
    const double disc = pi.disc();
    const double det_ref = (disc > 0) ? std::pow(2.0, -2.0 / 3) * std::cbrt(disc) / 3 : std::cbrt(-disc) / 3;
    CHECK(h.det() == doctest::Approx(det_ref).epsilon(1e-11));
    // h = (phi^-1)^T phi^-1 (disc > 0), 2^(1/3) (phi^-1)^T phi^-1 (disc < 0)
    const Sym2 hp = (disc > 0 ? 1.0 : std::cbrt(2.0)) * congruence(Sym2::identity(), phi.inverse());
    CHECK(rel_diff(h, hp) < 1e-11);
    if (disc > 0) {  // the closed form of the remark after Proposition propEllipseMax
      const double k = std::pow(2.0, -1.0 / 3) * 3 / std::cbrt(disc);
      const Sym2 hc{k * 2 * (pi.b * pi.b - pi.a * pi.c), k * (pi.b * pi.c - pi.a * pi.d), k * 2 * (pi.c * pi.c - pi.b * pi.d)};
      CHECK(rel_diff(h, hc) < 1e-11);
    }
  }
  // pi divisible by y (no x^3 term) and pi divisible by x
  for (const Cubic pi : {Cubic{0, 1, 0, -1}, Cubic{0, 1, 0.5, 2}, Cubic{2, 1, 0.3, 0}}) {
    const Cubic r = pi.compose(change_of_variables(pi));
    CHECK(std::fabs(r.a - 1) < 1e-12);
    CHECK(std::fabs(r.b) < 1e-12);
    CHECK(std::fabs(std::fabs(r.c) - 1) < 1e-12);
    CHECK(std::fabs(r.d) < 1e-12);
  }
}

TEST_CASE("shape_lp_p2: covariance h_{pi o phi} = phi^T h_pi phi") {
  for (int i = 0; i < 300; ++i) {
    const Cubic pi = random_cubic_with_disc((i % 2) ? 1 : -1);
    const Mat2 phi = random_invertible();
    const Sym2 lhs = shape_lp_p2(pi.compose(phi));
    const Sym2 rhs = congruence(shape_lp_p2(pi), phi);
    CHECK(rel_diff(lhs, rhs) < 1e-10);
  }
}

TEST_CASE("shape_lp_p2: unconstrained inclusion with contact and maximal area") {
  for (int i = 0; i < 300; ++i) {
    const Cubic pi = random_cubic_with_disc((i % 2) ? 1 : -1);
    const Sym2 h = shape_lp_p2(pi);
    CHECK(h.det() > 0);
    CHECK(min_ratio(h, pi) == doctest::Approx(1.0).epsilon(1e-9));
  }
  for (int i = 0; i < 6; ++i) {
    const Cubic pi = random_cubic_with_disc((i % 2) ? 1 : -1);
    const Sym2 h = shape_lp_p2(pi);
    // brute force with a harmless floor (h_pi >= floor Id, checked) against degenerate searches
    const double mu = mu_of(pi), floor = 1e-3 * mu;
    REQUIRE(eigen(h).l2 > floor);
    const double brute = brute_min_det(pi, floor, mu, h);
    CHECK(h.det() <= brute * (1 + 1e-8));  // nothing admissible has a larger area
    CHECK(brute <= h.det() * (1 + 1e-5));  // and the search finds it (its own convergence: 1e-5)
  }
}

TEST_CASE("shape_lp_p2(pi, alpha): the four regimes against brute force") {
  int seen[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < 8; ++i) {
    const Cubic pi = random_cubic_with_disc((i % 2) ? 1 : -1);
    const double mu = mu_of(pi);
    const double beta = eigen(shape_lp_p2(pi)).l2;
    const double apl = alpha_pi_of(pi, mu, beta);
    CHECK(beta <= apl * (1 + 1e-12));
    CHECK(apl <= mu * (1 + 1e-12));
    const double alphas[4] = {2 * mu, 0.5 * (apl + mu), beta + 0.5 * (apl - beta), 0.5 * beta};
    const int expected[4] = {1, 2, 3, 4};
    for (int k = 0; k < 4; ++k) {
      const double alpha = alphas[k];
      if (k == 2 && apl - beta < 1e-6 * mu) continue;
      const detail::P2Result r = detail::shape_lp_p2_detail(pi, alpha);
      CHECK(r.regime == expected[k]);
      ++seen[r.regime];
      check_constrained_properties(pi, alpha, r.h);
      const double brute = brute_min_det(pi, alpha, mu, r.h);
      INFO("regime ", r.regime, " alpha ", alpha, " det ", r.h.det(), " brute ", brute, " rel ", brute / r.h.det() - 1);
      CHECK(r.h.det() <= brute * (1 + 1e-8));
      CHECK(brute <= r.h.det() * (1 + 1e-6));
      if (k == 0) CHECK(rel_diff(r.h, Sym2::identity(alpha)) < 1e-15);
      if (k == 1) {  // U^T diag(mu, alpha) U
        const Eigen2 e = eigen(r.h);
        CHECK(e.l1 == doctest::Approx(mu).epsilon(1e-12));
        CHECK(e.l2 == doctest::Approx(alpha).epsilon(1e-12));
      }
      if (k == 3) CHECK(rel_diff(r.h, shape_lp_p2(pi)) < 1e-14);
    }
  }
  CHECK(seen[3] >= 5);
}

TEST_CASE("shape_lp_p2(pi, alpha): regime 3 (quadri-tangent family) against a 1-D search") {
  // many regime-3 cases of both signs of disc, so that every branch of the family is exercised
  // (for disc < 0 the optimum lies on either side of lambda = 2^(1/3); for disc > 0 any V wins)
  int tested = 0;
  for (int i = 0; i < 50; ++i) {
    const Cubic pi = random_cubic_with_disc((i % 2) ? 1 : -1);
    const double mu = mu_of(pi);
    const double beta = eigen(shape_lp_p2(pi)).l2;
    const double apl = alpha_pi_of(pi, mu, beta);
    if (apl - beta < 1e-6 * mu) continue;
    const double alpha = beta + uniform(0.02, 0.98) * (apl - beta);
    const detail::P2Result r = detail::shape_lp_p2_detail(pi, alpha);
    REQUIRE(r.regime == 3);
    check_constrained_properties(pi, alpha, r.h);
    const double brute = brute_1d(pi, alpha);
    INFO("alpha ", alpha, " det ", r.h.det(), " brute ", brute, " mu ", mu, " beta ", beta, " alpha_pi ", apl);
    CHECK(r.h.det() <= brute * (1 + 1e-8));
    CHECK(brute <= r.h.det() * (1 + 1e-6));
    ++tested;
  }
  CHECK(tested >= 35);
}

TEST_CASE("shape_lp_p2(pi, alpha): random alphas, inclusion, contact, H >= alpha Id, rotations") {
  for (int i = 0; i < 400; ++i) {
    const Cubic pi = random_cubic();
    const double mu = mu_of(pi);
    const double alpha = mu * std::exp(uniform(std::log(1e-4), std::log(2.0)));
    const Sym2 h = shape_lp_p2(pi, alpha);
    check_constrained_properties(pi, alpha, h);
    // rotation covariance h_{pi o U, alpha} = U^T h_{pi, alpha} U
    const Mat2 U = Mat2::rotation(uniform(0, 2 * M_PI));
    CHECK(rel_diff(shape_lp_p2(pi.compose(U), alpha), congruence(h, U)) < 1e-9);
    // homogeneity h_{t pi, t^(2/3) alpha} = t^(2/3) h_{pi, alpha}
    const double t = std::exp(uniform(-20, 20));
    const Cubic tpi{t * pi.a, t * pi.b, t * pi.c, t * pi.d};
    CHECK(rel_diff(shape_lp_p2(tpi, std::cbrt(t * t) * alpha), std::cbrt(t * t) * h) < 1e-10);
  }
}

TEST_CASE("shape_lp_p2(pi, alpha): continuity in alpha through mu_pi, alpha_pi, beta_pi") {
  for (int i = 0; i < 6; ++i) {
    const Cubic pi = random_cubic_with_disc((i % 2) ? 1 : -1);
    const double mu = mu_of(pi);
    const double beta = eigen(shape_lp_p2(pi)).l2;
    const double apl = alpha_pi_of(pi, mu, beta);
    for (const double center : {beta, apl, mu}) {
      Sym2 prev{};
      const int n = 2001;
      double max_jump = 0;
      for (int k = 0; k < n; ++k) {
        const double alpha = center * (1 + 1e-3 * (2.0 * k / (n - 1) - 1));
        const Sym2 h = shape_lp_p2(pi, alpha);
        if (k > 0) max_jump = std::fmax(max_jump, rel_diff(h, prev));
        prev = h;
      }
      // a relative step of 1e-6 in alpha; a square-root behaviour would give ~1e-3
      CHECK(max_jump < 2e-3);
    }
    // and a global sweep
    Sym2 prev{};
    double max_jump = 0;
    for (int k = 0; k <= 4000; ++k) {
      const double alpha = beta * 0.5 * std::pow(4 * mu / beta, k / 4000.0);
      const Sym2 h = shape_lp_p2(pi, alpha);
      if (k > 0) max_jump = std::fmax(max_jump, rel_diff(h, prev));
      prev = h;
    }
    CHECK(max_jump < 2e-2);
  }
}

TEST_CASE("shape_lp_p2(pi, alpha): degenerate x^3 and x^2 y, exact values, all alpha") {
  const Cubic x3{1, 0, 0, 0}, x2y{0, 1.0 / 3, 0, 0};
  const double mu_x2y = std::cbrt(4.0 / 27);
  for (double alpha = 1e-8; alpha < 1e3; alpha *= 1.3) {
    const Sym2 h3 = shape_lp_p2(x3, alpha);
    // x^3: regime 2 for alpha < mu = 1 (alpha_pi = beta_pi = 0): diag(1, alpha)
    const Sym2 e3 = alpha < 1 ? Sym2{1, 0, alpha} : Sym2::identity(alpha);
    CHECK(rel_diff(h3, e3) < 1e-12);
    check_constrained_properties(x3, alpha, h3);
    // x^2 y: the family diag(l, 4/(27 l^2)) with 4/(27 l^2) = alpha (alpha_pi = mu: two maxima)
    const Sym2 h2 = shape_lp_p2(x2y, alpha);
    const Sym2 e2 = alpha < mu_x2y ? Sym2{std::sqrt(4 / (27 * alpha)), 0, alpha} : Sym2::identity(alpha);
    // the problem's own conditioning: the ellipse reaches |y| = alpha^(-1/2), where a rounding
    // perturbation e y^3 of pi (from the rotation to the canonical frame) weighs e alpha^(-3/2)
    const double tol = std::fmax(1e-9, 1e-14 * std::pow(alpha / mu_x2y, -1.5));
    CHECK(rel_diff(h2, e2) < tol);
    check_constrained_properties(x2y, alpha, h2, tol);
    // the same after a change of variables (still exactly disc = 0)
    const Mat2 phi{1.3, 0.4, -0.7, 0.9};
    const Cubic x2y_phi = x2y.compose(phi);
    const Sym2 hp = shape_lp_p2(x2y_phi, alpha);
    REQUIRE(hp.finite());
    check_constrained_properties(x2y_phi, alpha, hp, 10 * tol);
  }
  // brute force on the degenerate ones
  for (double alpha : {0.01, 0.2}) {
    for (const Cubic pi : {x3, x2y, x2y.compose(Mat2{1.3, 0.4, -0.7, 0.9}), Cubic{1, 0.5, 0.25, 0.125}}) {
      const Sym2 h = shape_lp_p2(pi, alpha);
      const double brute = brute_min_det(pi, alpha, mu_of(pi), h);
      CHECK(h.det() <= brute * (1 + 1e-8));
      CHECK(brute <= h.det() * (1 + 1e-5));  // elongated ellipses: the search converges slowly
    }
  }
  // unconstrained: x^3 gives its (degenerate, bounded) limit; x^2 y-type has no bounded limit
  const Sym2 u3 = shape_lp_p2(x3);
  CHECK(rel_diff(u3, Sym2{1, 0, 0}) < 1e-14);
  CHECK(shape_lp_p2(Cubic{0, 0, 0, 0}).det() == 0);
}

TEST_CASE("shape_lp_p2(pi, alpha): continuity across disc = 0") {
  struct Path {
    Cubic base, dir;
  };
  const Path paths[] = {
      {{0, 1.0 / 3, 0, 0}, {0, 0, 0, 1}},     // x^2 y + t y^3: disc changes sign with t
      {{0, 1.0 / 3, 0, 0}, {1, 0, 0, 0}},     // x^2 y + t x^3: disc = 0 all along
      {{1, 0, 0, 0}, {0, 0, 0, 1}},           // x^3 + t y^3
      {{1, 0, 0, 0}, {0, 0, 1.0 / 3, 0}},     // x^3 + t x y^2
      {{1, 0.2, 0.3, 0.7}, {0.3, -0.1, 0.2, 0.5}},
  };
  for (const Path& p : paths) {
    for (double alpha : {1e-3, 0.05, 0.3}) {
      const Sym2 h0 = shape_lp_p2(p.base, alpha);
      double worst = 0;
      for (double t = 1e-2; t > 1e-13; t *= 0.5)
        for (double s : {-1.0, 1.0}) {
          const double ts = s * t;
          const Cubic pi{p.base.a + ts * p.dir.a, p.base.b + ts * p.dir.b, p.base.c + ts * p.dir.c, p.base.d + ts * p.dir.d};
          const Sym2 h = shape_lp_p2(pi, alpha);
          REQUIRE(h.finite());
          // Lipschitz-or-Hoelder-1/3 convergence towards the value at t = 0
          worst = std::fmax(worst, rel_diff(h, h0) / std::cbrt(t));
        }
      CHECK(worst < 50);
    }
  }
}

TEST_CASE("shape_lp_p2: near-degenerate, tiny and huge coefficients, invalid input") {
  for (double t : {1e-300, 1e-150, 1e-20, 1.0, 1e20, 1e150, 1e300}) {
    const Cubic pi{0.3 * t, -0.7 * t, 0.2 * t, 1.1 * t};
    const Sym2 h = shape_lp_p2(pi), h1 = shape_lp_p2(Cubic{0.3, -0.7, 0.2, 1.1});
    const double s = std::cbrt(t) * std::cbrt(t);
    CHECK(rel_diff((1 / s) * h, h1) < 1e-12);
    for (double alpha_n : {1e-6, 0.1, 1.0}) {
      const Sym2 hc = shape_lp_p2(pi, alpha_n * s), hc1 = shape_lp_p2(Cubic{0.3, -0.7, 0.2, 1.1}, alpha_n);
      CHECK(rel_diff((1 / s) * hc, hc1) < 1e-12);
    }
  }
  // near disc = 0 with a double root: unconstrained finite, constrained bounded
  for (double e : {1e-4, 1e-8, 1e-12, 1e-15}) {
    const Cubic pi{0, 1.0 / 3, 0, e};
    const Sym2 h = shape_lp_p2(pi);
    CHECK(h.finite());
    for (double alpha : {1e-6, 1e-2, 0.4}) {
      const Sym2 hc = shape_lp_p2(pi, alpha);
      // inclusion up to the problem's conditioning (see the x^2 y test)
      check_constrained_properties(pi, alpha, hc, std::fmax(1e-9, 1e-14 * std::pow(alpha / mu_of(pi), -1.5)));
    }
  }
  CHECK(rel_diff(shape_lp_p2(Cubic{0, 0, 0, 0}, 0.7), Sym2::identity(0.7)) == 0);
  CHECK_THROWS_AS(shape_lp_p2(Cubic{1, 0, 0, 0}, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(shape_lp_p2(Cubic{1, 0, 0, 0}, -1.0), std::invalid_argument);
  CHECK_THROWS_AS(shape_lp_p2(Cubic{1, NAN, 0, 0}, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(shape_lp_p2(Cubic{1, 0, 0, INFINITY}), std::invalid_argument);
  CHECK_THROWS_AS(change_of_variables(Cubic{1, 0, 0, 0}), std::domain_error);
}
