// Mesh(points, triangles), its numpy views, reading and writing through the program's mesh_io.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <cstdint>
#include <map>

#include <fmt/format.h>

#include "anisometric/adapt/io/mesh_io.hpp"
#include "arrays.hpp"
#include "py_mesh.hpp"

namespace anisometric::python {

using IndexArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

Mesh wrap(TriangleMesh&& mesh) { return Mesh{std::make_shared<const TriangleMesh>(std::move(mesh)), py::dict()}; }

double mesh_width(const TriangleMesh& mesh) {
  const auto [lo, hi] = std::minmax_element(mesh.vertices.begin(), mesh.vertices.end(), [](Vec2 a, Vec2 b) { return a.x < b.x; });
  return hi->x - lo->x;
}
double mesh_height(const TriangleMesh& mesh) {
  const auto [lo, hi] = std::minmax_element(mesh.vertices.begin(), mesh.vertices.end(), [](Vec2 a, Vec2 b) { return a.y < b.y; });
  return hi->y - lo->y;
}
double mesh_size(const TriangleMesh& mesh) { return std::max(mesh_width(mesh), mesh_height(mesh)); }

namespace {

Mesh make_mesh(const DoubleArray& points, const IndexArray& triangles) {
  if (points.ndim() != 2 || points.shape(1) != 2)
    throw std::invalid_argument(fmt::format("Mesh: points must have shape (N, 2), got {} dimension(s){}", points.ndim(),
                                            points.ndim() == 2 ? fmt::format(" ({}, {})", points.shape(0), points.shape(1)) : ""));
  if (triangles.ndim() != 2 || triangles.shape(1) != 3)
    throw std::invalid_argument(fmt::format("Mesh: triangles must have shape (M, 3), got {} dimension(s){}", triangles.ndim(),
                                            triangles.ndim() == 2 ? fmt::format(" ({}, {})", triangles.shape(0), triangles.shape(1)) : ""));
  check_finite(points, "Mesh: points");
  TriangleMesh mesh;
  const std::size_t n = static_cast<std::size_t>(points.shape(0)), m = static_cast<std::size_t>(triangles.shape(0));
  mesh.vertices.resize(n);
  std::copy_n(points.data(), 2 * n, reinterpret_cast<double*>(mesh.vertices.data()));
  mesh.triangles.resize(m);
  const std::int64_t* t = triangles.data();
  for (std::size_t i = 0; i < 3 * m; ++i) {
    if (t[i] < 0 || static_cast<std::size_t>(t[i]) >= n)
      throw std::invalid_argument(fmt::format("Mesh: triangle {} refers to vertex {} (there are {} points)", i / 3, t[i], n));
    mesh.triangles[i / 3][i % 3] = static_cast<int>(t[i]);
  }
  mesh.orient();
  try {
    mesh.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("Mesh: ") + e.what());
  }
  return wrap(std::move(mesh));
}

// A read-only numpy view of `data` that keeps `owner` (the Python Mesh) alive.
template <class T>
py::array view(const T* data, std::vector<py::ssize_t> shape, py::handle owner) {
  py::array a(py::dtype::of<T>(), std::move(shape), {}, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

Mesh read(const std::filesystem::path& path) {
  MeshData data;
  {
    py::gil_scoped_release release;
    data = read_mesh(path);
  }
  Mesh m = wrap(std::move(data.mesh));
  for (auto& [name, values] : data.point_fields) {
    const auto n = static_cast<py::ssize_t>(values.size());
    m.point_data[py::str(name)] = to_numpy(std::move(values), {n});
  }
  return m;
}

void write(const Mesh& m, const std::filesystem::path& path, const py::object& point_data) {
  std::map<std::string, std::vector<double>> fields;
  const py::dict d = point_data.is_none() ? m.point_data : py::dict(point_data);
  for (const auto& [key, value] : d) {
    const std::string name = py::str(key);
    const auto a = py::cast<DoubleArray>(value);
    check_shape(a, fmt::format("write: point_data['{}']", name), m->num_vertices(), 0);
    fields[name] = to_vector(a);
  }
  py::gil_scoped_release release;
  write_mesh(path, *m, fields);
}

}  // namespace

void bind_mesh(py::module_& m) {
  py::class_<Mesh>(m, "Mesh", R"(A conforming triangle mesh of a planar domain (triangles counter-clockwise).

Mesh(points, triangles): points (N, 2) float, triangles (M, 3) integer vertex indices; clockwise
triangles are re-oriented. Raises ValueError on a bad shape, a non-finite point, an index out of
range or a zero-area triangle.)")
      .def(py::init(&make_mesh), py::arg("points"), py::arg("triangles"))
      .def_property_readonly(
          "points", [](py::object self) {
            const Mesh& m = self.cast<const Mesh&>();
            return view(reinterpret_cast<const double*>(m->vertices.data()), {static_cast<py::ssize_t>(m->num_vertices()), 2}, self);
          },
          "(N, 2) float64 read-only view of the vertices (no copy)")
      .def_property_readonly(
          "triangles", [](py::object self) {
            const Mesh& m = self.cast<const Mesh&>();
            static_assert(sizeof(std::array<int, 3>) == 3 * sizeof(int));
            return view(reinterpret_cast<const int*>(m->triangles.data()), {static_cast<py::ssize_t>(m->num_triangles()), 3}, self);
          },
          "(M, 3) int32 read-only view of the triangles (no copy)")
      .def_property_readonly(
          "edges", [](const Mesh& m) {
            const EdgeTable e = build_edges(*m);
            py::array_t<int> a({static_cast<py::ssize_t>(e.edges.size()), py::ssize_t{2}});
            std::copy_n(reinterpret_cast<const int*>(e.edges.data()), 2 * e.edges.size(), a.mutable_data());
            return a;
          },
          "(E, 2) int32 edges (first < second): the order of the P2 edge nodes in recover_derivatives(data='P2')")
      .def_property_readonly("num_vertices", [](const Mesh& m) { return m->num_vertices(); })
      .def_property_readonly("num_triangles", [](const Mesh& m) { return m->num_triangles(); })
      .def_readwrite("point_data", &Mesh::point_data, "dict name -> (N,) nodal field (read from / written to files)")
      .def_static("read", &read, py::arg("path"),
                  "Read a .msh (gmsh), .vtu (VTK) or medit .mesh file with the program's reader; scalar nodal fields "
                  "go to point_data. Raises RuntimeError naming the file and the reason.")
      .def("write", &write, py::arg("path"), py::arg("point_data") = py::none(),
           "Write .msh (4.1), .vtu or medit .mesh (no fields) with the program's writer; point_data defaults to "
           "self.point_data.")
      .def_static(
          "rectangle",
          [](double x0, double x1, double y0, double y1, int nx, int ny) { return wrap(structured_rectangle(x0, x1, y0, y1, nx, ny)); },
          py::arg("x0"), py::arg("x1"), py::arg("y0"), py::arg("y1"), py::arg("nx"), py::arg("ny"),
          "Uniform mesh of [x0,x1]x[y0,y1]: nx*ny rectangles cut into two triangles each.")
      .def("__repr__", [](const Mesh& m) {
        return fmt::format("anisometric.Mesh({} vertices, {} triangles)", m->num_vertices(), m->num_triangles());
      });
}

}  // namespace anisometric::python
