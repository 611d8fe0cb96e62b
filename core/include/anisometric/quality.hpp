#pragma once
// Measuring a mesh against a metric: thesis W^{1,p} chapter, section "Quality of a
// triangulation generated from a metric", and Proposition propSTan for the sliverness.
// Inputs: a mesh and a metric at its vertices. Throws std::invalid_argument for a metric of the
// wrong size or not SPD, or a degenerate mesh.
#include <span>
#include <vector>

#include "anisometric/mesh.hpp"
#include "anisometric/sym2.hpp"

namespace anisometric {

// Sliverness S(T) = max(1, tan(theta/2)), theta the largest angle of T (Proposition propSTan).
double sliverness(Vec2 p, Vec2 q, Vec2 r);
// rho(T) = diam(T)^2 / |T| (4/sqrt 3 for an equilateral triangle).
double rho(Vec2 p, Vec2 q, Vec2 r);
// rho(sqrt(h) T): the same, measured in the constant metric h.
double rho_in_metric(Vec2 p, Vec2 q, Vec2 r, const Sym2& h);
// Length of the edge pq in the metric h: sqrt((q-p)^T h (q-p)).
double metric_length(Vec2 p, Vec2 q, const Sym2& h);

// Per-triangle values, with the metric h_T = h(barycentre) interpolated linearly from the
// vertex metrics (entry-wise, the mean of the three vertex matrices).
struct TriangleQuality {
  std::vector<double> sliverness;       // S(T)
  std::vector<double> rho;              // rho(sqrt(h_T) T)
  std::vector<double> log_size;         // e_T = ln(|T| sqrt(det h_T))
};
TriangleQuality triangle_quality(const TriangleMesh& mesh, std::span<const Sym2> vertex_metric);

struct MeshQuality {
  double S = 0;      // sqrt(mean S(T)^2)
  double rho = 0;    // mean rho(sqrt(h_T) T)
  double sigma = 0;  // exp(mean |e_T - mean e|)
};
MeshQuality mesh_quality(const TriangleMesh& mesh, std::span<const Sym2> vertex_metric);
MeshQuality summarize(const TriangleQuality& q);

// How well a remeshed mesh realises its metric where it matters: the share of a per-triangle
// weight (e.g. the local interpolation error^p in the metric's own norm) carried by the
// triangles with rho(sqrt(h_T) T) > rho_bad. A mesh that realises its metric has rho about 3
// everywhere (4/sqrt 3 = 2.31 for unit equilateral triangles); a remesher that leaves a "hole" of
// near-isotropic triangles inside a thin anisotropic layer gives rho 300-1500 there, and those
// few triangles carry most of the error (line layer of thickness 0.02, L2-P1, 2000 triangles:
// 10 triangles, 89% of the squared error). Throws std::invalid_argument for sizes that differ,
// a negative or non-finite weight, or rho_bad <= 0.
struct Realisation {
  std::size_t unrealised = 0;   // triangles with rho > rho_bad
  double share = 0;             // their part of the total weight (0 if the total is 0)
  double worst_rho = 0;
};
Realisation realisation(std::span<const double> rho, std::span<const double> weight, double rho_bad);

// Edge lengths in the metric (the average of the two end-point metrics' lengths), one per
// edge of build_edges(mesh).
std::vector<double> metric_edge_lengths(const TriangleMesh& mesh, const EdgeTable& edges,
                                        std::span<const Sym2> vertex_metric);

}  // namespace anisometric
