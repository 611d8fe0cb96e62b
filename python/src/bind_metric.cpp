// Derivative recovery, metric fields, the metric algebra and quality: thin bindings of the
// core (recovery.hpp, metric_field.hpp, regularisation.hpp, metric_algebra.hpp, quality.hpp).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>

#include <fmt/format.h>

#include "anisometric/metric_algebra.hpp"
#include "anisometric/metric_field.hpp"
#include "anisometric/quality.hpp"
#include "anisometric/recovery.hpp"
#include "anisometric/regularised_metric_field.hpp"
#include "anisometric/settings/run_settings.hpp"
#include "anisometric/shape_matrix.hpp"
#include "arrays.hpp"
#include "options.hpp"
#include "py_mesh.hpp"

namespace anisometric::python {

namespace {

DoubleArray as_array(const Options& o, const std::string& name) {
  try {
    return py::cast<DoubleArray>(o.find(name));
  } catch (const py::cast_error&) {
    o.fail(fmt::format("option '{}' must be a float array", name));
  }
}

// d^m f at the vertices from P1 nodal values (N,) or P2 nodes (N + E,): vertices, then the
// midpoints of mesh.edges in order.
DerivativeField recover(const TriangleMesh& mesh, const DoubleArray& values, int order, const std::string& data) {
  if (data == "P1") {
    check_shape(values, "values", mesh.num_vertices(), 0);
    check_finite(values, "values");
    py::gil_scoped_release release;
    return recover_derivatives_p1(mesh, {values.data(), mesh.num_vertices()}, order);
  }
  if (data != "P2") throw std::invalid_argument(fmt::format("data must be 'P1' or 'P2', got '{}'", data));
  const EdgeTable edges = build_edges(mesh);
  check_shape(values, "values (P2: vertices then edge midpoints)", mesh.num_vertices() + edges.edges.size(), 0, "P2 nodes");
  check_finite(values, "values", "P2 node");
  py::gil_scoped_release release;
  const std::size_t n = mesh.num_vertices();
  return recover_derivatives_p2(mesh, edges, {values.data(), n}, {values.data() + n, edges.edges.size()}, order);
}

py::array_t<double> derivatives_to_numpy(DerivativeField&& d) {
  const auto n = static_cast<py::ssize_t>(d.size());
  return to_numpy(std::move(d.values), {n, static_cast<py::ssize_t>(d.order + 1)});
}

// The settings of `anisometric adapt` (settings/run_settings.hpp: its defaults and checks) for
// the options given; its messages name the options as this module spells them.
RunSettings program_settings(const Options& o, const TriangleMesh* mesh) {
  RunRequest r;
  r.program = Program::Adapt;
  if (mesh) {
    double area = 0;
    for (std::size_t t = 0; t < mesh->num_triangles(); ++t) area += mesh->area(t);
    r.extent = {mesh_width(*mesh), mesh_height(*mesh), area};
  }
  r.norm = o.text("norm").value_or("L2");
  r.p = o.number_or_inf("p");
  r.degree = o.integer("degree").value_or(1);
  r.alpha = o.number("a_max");
  r.target = o.number("target");
  r.hmin = o.number("h_min");
  r.hmax = o.number("h_max");
  r.grading = o.number("grading");
  r.lipschitz = o.number("lipschitz");
  try {
    return resolve_settings(r);
  } catch (const SettingsError& e) {
    std::string m = e.what();
    for (auto [from, to] : {std::pair{"--hmin", "h_min"}, {"--hmax", "h_max"}, {"--alpha", "a_max"}, {"--norm", "norm"},
                            {"--p ", "p "}, {"--", ""}}) {
      for (std::size_t at; (at = m.find(from)) != std::string::npos;) m.replace(at, std::string(from).size(), to);
    }
    o.fail(m);
  }
}

const std::vector<OptionName> kSpecOptions = {{{"norm"}}, {{"p"}}, {{"degree"}}, {{"a_max"}}};

std::vector<OptionName> with(std::vector<OptionName> a, const std::vector<OptionName>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The metric, and the remeshing options the program uses with it (gradation and smoothing off
// for a Lipschitz-bounded metric).
py::tuple metric_field(const Mesh& mesh, const py::kwargs& kwargs) {
  const Options o("metric_field", kwargs,
                  with(kSpecOptions, {{{"values"}}, {{"derivatives"}}, {{"data"}}, {{"target", "target_complexity"}},
                                      {{"h_min"}}, {{"h_max"}}, {{"grading"}}, {{"lipschitz"}}}));
  const RunSettings settings = program_settings(o, &*mesh);
  const MetricOptions& mo = settings.metric;
  if (o.has("values") == o.has("derivatives")) o.fail("give exactly one of values= or derivatives=");
  DerivativeField d;
  if (o.has("values")) {
    d = recover(*mesh, as_array(o, "values"), mo.spec.order(), o.text("data").value_or("P1"));
  } else {
    if (o.has("data")) o.fail("data= goes with values=, not with derivatives=");
    const DoubleArray a = as_array(o, "derivatives");
    check_shape(a, fmt::format("derivatives (order {} for degree {})", mo.spec.order(), mo.spec.degree), mesh->num_vertices(),
                static_cast<std::size_t>(mo.spec.order() + 1));
    check_finite(a, "derivatives");
    d.order = mo.spec.order();
    d.values = to_vector(a);
  }
  std::vector<Sym2> metric;
  {
    py::gil_scoped_release release;
    metric = build_regularised_metric_field(*mesh, d, mo, settings.regularisation).metric;
  }
  py::dict remesh;  // what `anisometric adapt` hands the remesher with this metric
  if (settings.remesh.gradation >= 0) remesh["gradation"] = settings.remesh.gradation;
  if (settings.remesh.smoothing >= 0) remesh["smoothing"] = settings.remesh.smoothing;
  return py::make_tuple(to_numpy(std::move(metric)), remesh);
}

py::array_t<double> shape_matrix_of(const DoubleArray& derivatives, const py::kwargs& kwargs) {
  const Options o("shape_matrix", kwargs, kSpecOptions);
  const MetricSpec spec = program_settings(o, nullptr).metric.spec;
  check_shape(derivatives, fmt::format("derivatives (order {} for degree {})", spec.order(), spec.degree),
              static_cast<std::size_t>(spec.order() + 1), 0, "derivatives");
  const Sym2 h = shape_matrix(spec, {derivatives.data(), static_cast<std::size_t>(derivatives.size())});
  return to_numpy(std::vector<Sym2>{h}).reshape({3});
}

// The (N, 3) metrics of *args, checked; `arrays` keeps converted copies alive for the views.
struct MetricArgs {
  std::vector<DoubleArray> arrays;
  std::vector<std::span<const Sym2>> views;
};
MetricArgs metrics_of(const py::args& args, const char* who, std::size_t at_least) {
  if (args.size() < at_least) throw std::invalid_argument(fmt::format("{}: give at least {} metrics", who, at_least));
  MetricArgs out;
  std::size_t n = 0;
  for (std::size_t k = 0; k < args.size(); ++k) {
    out.arrays.push_back(py::cast<DoubleArray>(args[k]));
    const DoubleArray& a = out.arrays.back();
    if (k == 0) n = a.ndim() == 2 ? static_cast<std::size_t>(a.shape(0)) : 0;
    out.views.push_back(metric_view(a, fmt::format("{}: metric {}", who, k), n));
  }
  return out;
}

py::array_t<double> intersect_all(const py::args& args) {
  const MetricArgs args_in = metrics_of(args, "intersect", 2);
  const auto& m = args_in.views;
  std::vector<Sym2> out(m[0].begin(), m[0].end());
  py::gil_scoped_release release;
  for (std::size_t k = 1; k < m.size(); ++k)
    for (std::size_t v = 0; v < out.size(); ++v) out[v] = intersect(out[v], m[k][v]);
  return to_numpy(std::move(out));
}

py::array_t<double> average(const py::args& args, const py::object& weights_obj) {
  const MetricArgs args_in = metrics_of(args, "average", 1);
  const auto& m = args_in.views;
  std::vector<double> w(m.size(), 1.0);
  if (!weights_obj.is_none()) {
    w = py::cast<std::vector<double>>(weights_obj);
    if (w.size() != m.size())
      throw std::invalid_argument(fmt::format("average: {} weights for {} metrics", w.size(), m.size()));
  }
  double total = 0;
  for (double x : w) {
    if (!(x >= 0) || !std::isfinite(x)) throw std::invalid_argument(fmt::format("average: weight {} is not >= 0", x));
    total += x;
  }
  if (!(total > 0)) throw std::invalid_argument("average: the weights sum to 0");
  std::vector<Sym2> out(m[0].size());
  for (std::size_t k = 0; k < m.size(); ++k)
    for (std::size_t v = 0; v < out.size(); ++v) out[v] = out[v] + (w[k] / total) * m[k][v];
  return to_numpy(std::move(out));
}

py::array_t<double> enforce_spd(const Mesh& mesh, const DoubleArray& metric, const py::kwargs& kwargs) {
  const Options o("enforce_spd", kwargs, {{{"h_min"}}, {{"h_max"}}, {{"a_max"}}});
  const double hmin = o.number("h_min").value_or(defaults::hmin), hmax = o.number("h_max").value_or(mesh_size(*mesh));
  const double a_max = o.number("a_max").value_or(0);
  if (!(hmin > 0) || !(hmin < hmax)) o.fail(fmt::format("need 0 < h_min < h_max, got {} and {}", hmin, hmax));
  if (a_max != 0 && !(a_max >= 1)) o.fail(fmt::format("a_max must be >= 1 (or 0 for no limit), got {}", a_max));
  check_shape(metric, "enforce_spd: metric", mesh->num_vertices(), 3);
  check_finite(metric, "enforce_spd: metric");
  const auto* m = reinterpret_cast<const Sym2*>(metric.data());
  std::vector<Sym2> out(mesh->num_vertices());
  const double lmin = 1 / (hmax * hmax), lmax = 1 / (hmin * hmin);
  // |eigenvalues| clamped to [1/h_max^2, 1/h_min^2], then the anisotropy cap (eq. defMAlpha)
  for (std::size_t v = 0; v < out.size(); ++v) {
    const Eigen2 e = eigen(m[v]);
    out[v] = from_eigen(std::clamp(std::fabs(e.l1), lmin, lmax), std::clamp(std::fabs(e.l2), lmin, lmax), e.cs, e.sn);
    if (a_max > 0) out[v] = cap_anisotropy(out[v], a_max);
  }
  return to_numpy(std::move(out));
}

double complexity(const Mesh& mesh, const DoubleArray& metric) {
  return predicted_triangle_count(*mesh, metric_view(metric, "complexity: metric", mesh->num_vertices()));
}

py::tuple quality(const Mesh& mesh, const py::object& metric) {
  std::vector<Sym2> identity;
  std::span<const Sym2> h;
  DoubleArray keep;
  if (metric.is_none()) {
    identity.assign(mesh->num_vertices(), Sym2::identity());
    h = identity;
  } else {
    keep = py::cast<DoubleArray>(metric);
    h = metric_view(keep, "quality: metric", mesh->num_vertices());
  }
  MeshQuality q;
  {
    py::gil_scoped_release release;
    q = mesh_quality(*mesh, h);
  }
  return py::make_tuple(q.S, q.rho, q.sigma);
}

}  // namespace

void bind_metric(py::module_& m) {
  py::dict d;  // the programs' defaults (settings/run_settings.hpp), for clients that mimic them
  d["target"] = defaults::target, d["h_min"] = defaults::hmin;
  d["study_a_max_p1"] = defaults::study_alpha_p1, d["study_hmax_factor"] = defaults::hmax_factor;
  d["study_iterations"] = defaults::study_iterations, d["study_tolerance"] = defaults::study_tolerance;
  m.attr("program_defaults") = d;
  m.def(
      "recover_derivatives",
      [](const Mesh& mesh, const DoubleArray& values, int order, const std::string& data) {
        return derivatives_to_numpy(recover(*mesh, values, order, data));
      },
      py::arg("mesh"), py::arg("values"), py::arg("order") = 2, py::arg("data") = "P1",
      R"(m-th derivatives d^m f/dx^(m-i)dy^i (i = 0..m) at the vertices, (N, m+1), recovered by the
program's least-squares fits from P1 values (N,) or P2 nodes (N + E,): vertices, then the
midpoints of mesh.edges in order. order: 2 (Hessian) or 3.)");
  m.def("metric_field", &metric_field, py::arg("mesh"),
        R"((metric, remesh options): the optimal metric at the vertices, (N, 3) = m11, m12, m22, as `anisometric adapt` builds it.
Keywords: values= (P1 (N,) or, with data='P2', (N+E,)) or derivatives= ((N, degree+2)); norm='L2'|'Lp'|
'H1'|'W1p', p=, degree=1|2, target= (alias target_complexity; triangles), h_min=, h_max=, a_max=,
grading=, lipschitz= (defaults: the program's). Raises ValueError on bad input.)");
  m.def("shape_matrix", &shape_matrix_of, py::arg("derivatives"),
        "The shape matrix (m11, m12, m22) of one point, as `anisometric metric` prints it; norm=, p=, degree=, a_max=.");
  m.def("intersect", &intersect_all, "Vertex-wise intersection of two or more (N, 3) metrics (simultaneous reduction).");
  m.def("average", &average, py::arg("weights") = py::none(),
        "Vertex-wise weighted mean of (N, 3) metrics (weights normalised to sum 1; default equal).");
  m.def("enforce_spd", &enforce_spd, py::arg("mesh"), py::arg("metric"),
        "|eigenvalues| clamped to [1/h_max^2, 1/h_min^2], then anisotropy capped at a_max (0: none).");
  m.def("complexity", &complexity, py::arg("mesh"), py::arg("metric"),
        "Predicted triangle count (4/sqrt 3) * integral of sqrt(det metric) over the mesh.");
  m.def("quality", &quality, py::arg("mesh"), py::arg("metric") = py::none(),
        "(S, rho, sigma) of the mesh in the metric (identity if None): sliverness, rho(T,h), size scatter.");
}

}  // namespace anisometric::python
