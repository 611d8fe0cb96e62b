// The global minimum of the sampled largest-ellipse problem by the upper convex hull of the lifted
// samples (see ellipse_hull.hpp).
#include "ellipse_hull.hpp"

#include <cmath>

namespace anisometric::detail {

namespace {

constexpr int kN = kDirections;
constexpr int kFaces = kN - 2;

// (cos 2theta_i, sin 2theta_i): the lifted points' positions on the unit circle, counterclockwise.
struct LiftTable {
  double x[kN], y[kN];
  LiftTable() {
    for (int i = 0; i < kN; ++i) {
      const double a = 2 * 3.14159265358979323846 * i / kN;
      x[i] = std::cos(a), y[i] = std::sin(a);
    }
  }
};
const LiftTable& lift() {
  static const LiftTable table;
  return table;
}

struct Face {
  Sym2 h;
  double det = HUGE_VAL;
  int at[3] = {0, 0, 0};
};

// The plane m + d x + b y = w through three lifted points (Cramer), as H = [[m + d, b], [b, m - d]].
Sym2 plane_through(const LiftTable& t, const double* w, int i, int k, int j) {
  const double x1 = t.x[k] - t.x[i], y1 = t.y[k] - t.y[i], x2 = t.x[j] - t.x[i], y2 = t.y[j] - t.y[i];
  const double w1 = w[k] - w[i], w2 = w[j] - w[i], det = x1 * y2 - x2 * y1;
  const double d = (w1 * y2 - w2 * y1) / det, b = (x1 * w2 - x2 * w1) / det;
  const double m = w[i] - d * t.x[i] - b * t.y[i];
  return {m + d, b, m - d};
}

// The third vertex of the upper-hull face on the edge (i, j) among the points i < k < j (they lie
// on one side of the chord): planes through the edge are z = l(x) + s dist(x), l the plane through
// the edge with no slope across it; the face's plane is the lowest one above every point, the
// largest of s_k = (w_k - l(x_k)) / dist(x_k).
int apex(const LiftTable& t, const double* w, int i, int j) {
  const double ex = t.x[j] - t.x[i], ey = t.y[j] - t.y[i], inv = 1 / (ex * ex + ey * ey), dw = w[j] - w[i];
  int best = i + 1;
  double num_best = -HUGE_VAL, den_best = 1;  // s_k = num / den, den > 0: compared by cross products
  for (int k = i + 1; k < j; ++k) {
    const double vx = t.x[k] - t.x[i], vy = t.y[k] - t.y[i];
    const double along = (ex * vx + ey * vy) * inv, across = vx * ey - vy * ex;  // across > 0
    const double num = w[k] - w[i] - dw * along;
    if (num * den_best > num_best * across) num_best = num, den_best = across, best = k;
  }
  return best;
}

// The vertex's matrix with the floor: H + max(0, r - lambda_min) Id; det +inf when not SPD.
void floored(Face& f, double r) {
  const double m = 0.5 * (f.h.a + f.h.c), half = 0.5 * (f.h.a - f.h.c), rho = std::sqrt(half * half + f.h.b * f.h.b);
  const double lift_by = std::fmax(0.0, r - (m - rho));
  f.h.a += lift_by, f.h.c += lift_by;
  const double det = (m + lift_by - rho) * (m + lift_by + rho);
  f.det = det > 0 && std::isfinite(det) ? det : HUGE_VAL;
}

// Two vertices stand for the same contacts when every sample of each is a neighbour (or the same
// direction) of a sample of the other: the vertices around one optimum of the exact problem (its
// contacts fall between samples; a pair of neighbours stands for one contact).
bool near_one_of(int i, const int* at) {
  for (int k = 0; k < 3; ++k) {
    const int d = (i - at[k] + kN) % kN;
    if (d <= 1 || d == kN - 1) return true;
  }
  return false;
}
bool same_contacts(const int* a, const int* b) {
  for (int k = 0; k < 3; ++k)
    if (!near_one_of(a[k], b) || !near_one_of(b[k], a)) return false;
  return true;
}

// All faces of the upper hull (an explicit stack of the edges still to be closed).
int hull_faces(const double* w, double r, Face* faces) {
  const LiftTable& t = lift();
  struct Edge {
    int i, j;
  };
  Edge stack[kN];
  int top = 0, nf = 0;
  stack[top++] = {0, kN - 1};
  while (top > 0) {
    const Edge e = stack[--top];
    if (e.j - e.i < 2) continue;
    const int k = apex(t, w, e.i, e.j);
    Face& f = faces[nf];
    f.at[0] = e.i, f.at[1] = k, f.at[2] = e.j;
    f.h = plane_through(t, w, e.i, k, e.j);
    floored(f, r);
    stack[top++] = {e.i, k};
    stack[top++] = {k, e.j};
    ++nf;
  }
  return nf;
}

}  // namespace

int sampled_vertices(const double* w, double r, HullVertex* out, int max_out) {
  Face faces[kFaces];
  const int nf = hull_faces(w, r, faces);
  // the kCandidates SPD faces of least det, by increasing det (insertion into a bounded list)
  constexpr int kCandidates = 16;
  int order[kCandidates], n = 0;
  for (int f = 0; f < nf; ++f) {
    if (!(faces[f].det < HUGE_VAL) || (n == kCandidates && !(faces[f].det < faces[order[n - 1]].det))) continue;
    int at = n < kCandidates ? n++ : n - 1;
    for (; at > 0 && faces[order[at - 1]].det > faces[f].det; --at) order[at] = order[at - 1];
    order[at] = f;
  }
  int kept = 0;
  for (int i = 0; i < n && kept < max_out; ++i) {
    const Face& f = faces[order[i]];
    bool seen = false;
    for (int j = 0; j < kept && !seen; ++j) seen = same_contacts(f.at, out[j].at);
    if (!seen) out[kept++] = {f.h, f.det, {f.at[0], f.at[1], f.at[2]}};
  }
  return kept;
}

}  // namespace anisometric::detail
