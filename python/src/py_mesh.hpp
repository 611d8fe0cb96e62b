#pragma once
// The Python `Mesh`: a shared, immutable TriangleMesh and the nodal fields read with it.
// Bindings of the module live in one file per part (bind_*.cpp), registered by module.cpp.
// Inputs: numpy points and triangles. Throws std::invalid_argument (Python ValueError) for shapes,
// indices or folded triangles.
#include <pybind11/pybind11.h>

#include <memory>

#include "anisometric/mesh.hpp"

namespace anisometric::python {

namespace py = pybind11;

struct Mesh {
  std::shared_ptr<const TriangleMesh> mesh;
  py::dict point_data;  // name -> (N,) float64 array (from Mesh.read, or set by the user)

  const TriangleMesh& operator*() const { return *mesh; }
  const TriangleMesh* operator->() const { return mesh.get(); }
};

Mesh wrap(TriangleMesh&& mesh);
// The sides of the mesh's bounding box; mesh_size is the larger (the programs' default h_max).
double mesh_width(const TriangleMesh& mesh);
double mesh_height(const TriangleMesh& mesh);
double mesh_size(const TriangleMesh& mesh);

void bind_mesh(py::module_& m);
void bind_metric(py::module_& m);
void bind_adapt(py::module_& m);

}  // namespace anisometric::python
