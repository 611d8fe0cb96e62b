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

// Whether the lifted point k lies above the plane of the face (i, a, j), listed counterclockwise:
// the 3x3 determinant of the differences to point i is the height of k above the plane times
// twice the (positive) area of the projected triangle.
bool above(const LiftTable& t, const double* w, int i, int a, int j, int k) {
  const double ax = t.x[a] - t.x[i], ay = t.y[a] - t.y[i], aw = w[a] - w[i];
  const double jx = t.x[j] - t.x[i], jy = t.y[j] - t.y[i], jw = w[j] - w[i];
  const double kx = t.x[k] - t.x[i], ky = t.y[k] - t.y[i], kw = w[k] - w[i];
  return ax * (jy * kw - jw * ky) - ay * (jx * kw - jw * kx) + aw * (jx * ky - jy * kx) > 0;
}

// The order in which triangulate inserts the points: 0, kN - 1, then a fixed pseudo-random
// permutation of the others, each with its two neighbours among the points inserted before it.
struct InsertionOrder {
  int point[kN], prev[kN], next[kN];
  InsertionOrder() {
    for (int i = 0; i < kN; ++i) point[i] = i;
    point[1] = kN - 1, point[kN - 1] = 1;
    unsigned state = 12345;  // Fisher-Yates on point[2..kN-1] with a fixed linear congruential sequence
    for (int i = kN - 1; i > 2; --i) {
      state = state * 1103515245u + 12345u;
      const int j = 2 + static_cast<int>((state >> 16) % static_cast<unsigned>(i - 1));
      const int tmp = point[i];
      point[i] = point[j], point[j] = tmp;
    }
    bool in[kN] = {};
    in[0] = in[kN - 1] = true;
    for (int s = 2; s < kN; ++s) {
      const int k = point[s];
      int l = k - 1, r = k + 1;
      while (!in[l]) --l;
      while (!in[r]) ++r;
      prev[s] = l, next[s] = r, in[k] = true;
    }
  }
};
const InsertionOrder& insertion_order() {
  static const InsertionOrder order;
  return order;
}

// The triangulation of the polygon by the upper hull, as the apex of every directed edge:
// apex[u][v] = c for each face (u, v, c) listed counterclockwise (and its rotations), -1 where
// no face lies on the left of u -> v. Built by inserting the points in a fixed random order
// (Bowyer-Watson on the convex polygon): point k, outside the polygon of the points before it,
// sees the boundary edge (prev, next) of its neighbours; the faces below it form a connected
// region behind that edge (the faces of a convex hull visible from a point outside it), removed
// by a walk from the edge, and k is joined to the chain of the region's boundary. In random
// order a point creates less than 3 faces on average (its degree minus one; the mean degree in a
// triangulated convex polygon is below 4): O(kN) tests in all, the stacks below kN deep
// (in the polygon's order, or by the apex search of every chord among the points under it, the
// work is quadratic in the fans around the highest samples).
using ApexTable = signed char[kN][kN];
void triangulate(const LiftTable& t, const double* w, ApexTable& apex) {
  const InsertionOrder& order = insertion_order();
  for (auto& row : apex)
    for (signed char& a : row) a = -1;
  auto face = [&](int u, int v, int c) {
    apex[u][v] = static_cast<signed char>(c), apex[v][c] = static_cast<signed char>(u), apex[c][u] = static_cast<signed char>(v);
  };
  face(0, order.point[2], kN - 1);
  struct Edge {
    int u, v;  // the face on the left of u -> v is the one tested, the new point is on its right
  };
  Edge stack[kN], chain[kN];
  for (int s = 3; s < kN; ++s) {
    const int k = order.point[s];
    int top = 0, m = 0;
    stack[top++] = {order.prev[s], order.next[s]};
    while (top > 0) {  // in order along the boundary: (u, c) before (c, v)
      const Edge e = stack[--top];
      const int c = apex[e.u][e.v];
      if (c < 0 || !above(t, w, e.u, e.v, c, k)) {
        chain[m++] = e;  // a boundary edge of the region: its face stays
        continue;
      }
      stack[top++] = {c, e.v};
      stack[top++] = {e.u, c};
    }
    for (int l = 0; l < m; ++l) face(chain[l].v, chain[l].u, k);
  }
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
    const int d = i > at[k] ? i - at[k] : at[k] - i;  // cyclically: 0, 1 or kN - 1
    if (d <= 1 || d == kN - 1) return true;
  }
  return false;
}
bool same_contacts(const int* a, const int* b) {
  for (int k = 0; k < 3; ++k)
    if (!near_one_of(a[k], b) || !near_one_of(b[k], a)) return false;
  return true;
}

// All faces of the upper hull, read from the triangulation by the recursion on the chords from
// (0, kN - 1) (an explicit stack of the chords still to be closed).
int hull_faces(const double* w, double r, Face* faces) {
  const LiftTable& t = lift();
  ApexTable apex;
  triangulate(t, w, apex);
  struct Edge {
    int i, j;
  };
  Edge stack[kN];
  int top = 0, nf = 0;
  stack[top++] = {0, kN - 1};
  while (top > 0) {
    const Edge e = stack[--top];
    if (e.j - e.i < 2) continue;
    const int k = apex[e.j][e.i];  // the face (i, k, j), i < k < j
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
