// Remeshing to a metric (the program's remeshers), P1 transfer between meshes, and the
// interpolation errors of a function given as an expression string or a Python callable.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>

#include <fmt/format.h>

#include "anisometric/adapt/loop/adaptation_loop.hpp"
#include "anisometric/adapt/remesh/domain.hpp"
#include "anisometric/adapt/remesh/gmsh_metric_fix.hpp"
#include "anisometric/adapt/remesh/remesher.hpp"
#include "anisometric/expression.hpp"
#include "anisometric/interpolation_error.hpp"
#include "anisometric/point_location.hpp"
#include "arrays.hpp"
#include "options.hpp"
#include "py_mesh.hpp"

namespace anisometric::python {

namespace {

Mesh adapt(const Mesh& mesh, const DoubleArray& metric, const py::kwargs& kwargs) {
  const Options o("adapt", kwargs, {{{"remesher"}}, {{"gradation"}}, {{"smoothing"}}, {{"verbosity"}}});
  RemeshOptions ro;
  ro.gradation = o.number("gradation").value_or(ro.gradation);
  ro.smoothing = o.integer("smoothing").value_or(ro.smoothing);
  ro.verbosity = o.integer("verbosity").value_or(ro.verbosity);
  const std::string name = o.text("remesher").value_or("gmsh");
  std::unique_ptr<Remesher> remesher;
  if (name == "gmsh") remesher = make_gmsh_bamg_remesher(ro);
  else if (name == "ffbamg") remesher = make_ffbamg_remesher(ro);
  else o.fail(fmt::format("unknown remesher '{}' (gmsh or ffbamg)", name));
  const std::span<const Sym2> h = metric_view(metric, "adapt: metric", mesh->num_vertices());
  TriangleMesh out;
  {
    py::gil_scoped_release release;
    out = remesher->remesh(Domain::mesh_boundary(*mesh), *mesh, h);
  }
  return wrap(std::move(out));
}

py::array_t<double> interpolate(const DoubleArray& values, const Mesh& from, const Mesh& to) {
  const std::size_t width = values.ndim() == 2 ? static_cast<std::size_t>(values.shape(1)) : 1;
  if (values.ndim() == 1) check_shape(values, "interpolate: values", from->num_vertices(), 0, "vertices of the old mesh");
  else check_shape(values, "interpolate: values", from->num_vertices(), width, "vertices of the old mesh");
  check_finite(values, "interpolate: values");
  std::vector<double> out;
  {
    py::gil_scoped_release release;
    out = transfer_vertex_data(*from, to_vector(values), static_cast<int>(width), *to);
  }
  const auto n = static_cast<py::ssize_t>(to->num_vertices());
  return values.ndim() == 1 ? to_numpy(std::move(out), {n}) : to_numpy(std::move(out), {n, static_cast<py::ssize_t>(width)});
}

// A Python callable f(x, y) -> float as a SmoothFunction; the gradient from `gradient(x, y)`
// -> (f_x, f_y) when given, else by the 4th-order central difference with step `step`.
// Each call takes the GIL, so the error computation itself runs without it.
class PythonFunction : public SmoothFunction {
 public:
  PythonFunction(py::function f, py::object gradient, double step)
      : f_(std::move(f)), gradient_(std::move(gradient)), step_(step) {}
  ~PythonFunction() override {
    py::gil_scoped_acquire gil;
    f_ = {};
    gradient_ = {};
  }
  Taylor3 taylor(double x, double y, int order) const override {
    if (order > 1) throw std::invalid_argument("a Python callable gives values and gradients only; use an expression string");
    py::gil_scoped_acquire gil;
    Taylor3 t;
    t.f = call(x, y);
    if (order == 0) return t;
    if (!gradient_.is_none()) {
      const auto g = gradient_(x, y).cast<std::array<double, 2>>();
      t.d1 = g;
      return t;
    }
    const double h = step_;
    auto d = [&](double dx, double dy) {
      return (-call(x + 2 * h * dx, y + 2 * h * dy) + 8 * call(x + h * dx, y + h * dy) - 8 * call(x - h * dx, y - h * dy) +
              call(x - 2 * h * dx, y - 2 * h * dy)) / (12 * h);
    };
    t.d1 = {d(1, 0), d(0, 1)};
    return t;
  }
  bool thread_safe() const override { return false; }  // one thread: no GIL traffic between threads

 private:
  double call(double x, double y) const { return f_(x, y).cast<double>(); }
  py::function f_;
  py::object gradient_;
  double step_;
};

py::dict interpolation_errors_of(const Mesh& mesh, const py::object& f, const py::kwargs& kwargs) {
  const Options o("interpolation_errors", kwargs, {{{"gradient"}}, {{"quadrature"}}});
  QuadratureOptions q;
  q.subdivisions = o.integer("quadrature").value_or(q.subdivisions);
  if (q.subdivisions < 1 || q.subdivisions > 64) o.fail(fmt::format("quadrature must be in 1..64, got {}", q.subdivisions));
  std::unique_ptr<SmoothFunction> fn;
  if (py::isinstance<py::str>(f)) {
    fn = parse_expression(f.cast<std::string>());
  } else if (PyCallable_Check(f.ptr())) {
    const py::handle g = o.find("gradient");
    fn = std::make_unique<PythonFunction>(f.cast<py::function>(), g ? py::reinterpret_borrow<py::object>(g) : py::none(),
                                          1e-3 * mesh_size(*mesh));
  } else {
    throw std::invalid_argument("interpolation_errors: f must be an expression string or a callable f(x, y)");
  }
  InterpolationErrors e;
  {
    py::gil_scoped_release release;
    e = interpolation_errors(*mesh, *fn, q);
  }
  py::dict d;
  d["L2_P1"] = e.L2_P1, d["H1_P1"] = e.H1_P1, d["L2_P2"] = e.L2_P2, d["H1_P2"] = e.H1_P2;
  return d;
}

}  // namespace

void bind_adapt(py::module_& m) {
  m.def("adapt", &adapt, py::arg("mesh"), py::arg("metric"),
        R"(A new mesh of the domain of `mesh` (its boundary) whose edges have unit length in `metric`
((N, 3) at the vertices of `mesh`). remesher='gmsh' (BAMG in gmsh, with the program's fix for
gmsh < 4.9) or 'ffbamg'; gradation=, smoothing= as `anisometric adapt --gradation/--smoothing`.)");
  m.def("interpolate", &interpolate, py::arg("values"), py::arg("old"), py::arg("new"),
        "P1 interpolation of vertex values ((N_old,) or (N_old, k)) from mesh `old` to the vertices of `new`.");
  m.def("interpolation_errors", &interpolation_errors_of, py::arg("mesh"), py::arg("f"),
        R"(dict L2_P1, H1_P1, L2_P2, H1_P2: ||f - I_k f|| of the Lagrange interpolants (the program's errors).
f: an expression string in x, y (exact derivatives) or a callable f(x, y) -> float (gradient=
callable -> (f_x, f_y), else 4th-order central differences); quadrature= sub-triangles per side
(default 4, as `anisometric adapt` below 10k triangles).)");
  m.attr("gmsh_fix_compiled_in") = gmsh_fix::compiled_in();
}

}  // namespace anisometric::python
