// The `anisometric` Python module (_anisometric, wrapped by anisometric/__init__.py).
#include <pybind11/pybind11.h>

#include "py_mesh.hpp"

PYBIND11_MODULE(_anisometric, m) {
  m.doc() = "Optimal anisotropic metrics and remeshing (J.-M. Mirebeau's thesis) on numpy arrays";
  anisometric::python::bind_mesh(m);
  anisometric::python::bind_metric(m);
  anisometric::python::bind_adapt(m);
}
