#pragma once
// numpy <-> the core's types for the Python module: input checks that name the offending
// argument, shape or vertex (ValueError, through std::invalid_argument), and outputs that hand
// a moved std::vector to numpy without copying it.
// Inputs: numpy arrays and the expected shapes. Throws std::invalid_argument (Python ValueError)
// naming the array and the shape.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "anisometric/mesh.hpp"
#include "anisometric/sym2.hpp"

namespace anisometric::python {

namespace py = pybind11;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The mesh the Python `Mesh` wraps (shared so that numpy views can keep it alive).
using MeshPtr = std::shared_ptr<TriangleMesh>;

// (rows, cols) checks: "<what> must have shape (N, 3) with N = 120 vertices, got (119, 3)".
// cols = 0 accepts a 1-D array of `rows` values. Non-finite entries name the row.
void check_shape(const DoubleArray& a, const std::string& what, std::size_t rows, std::size_t cols,
                 const std::string& rows_name = "vertices");
void check_finite(const DoubleArray& a, const std::string& what, const std::string& row_name = "vertex");

// A (N, 3) array of metrics m11, m12, m22 seen as Sym2 without a copy, after checking its
// shape against the mesh and that every row is finite and SPD ("<what>: vertex 7 is not SPD
// (m11 = 1, m12 = 2, m22 = 1): the metric must be symmetric positive definite").
std::span<const Sym2> metric_view(const DoubleArray& a, const std::string& what, std::size_t vertices);

// A std::vector moved into a numpy array of the given shape (no copy; freed with the array).
py::array_t<double> to_numpy(std::vector<double>&& v, std::vector<py::ssize_t> shape);
py::array_t<double> to_numpy(std::vector<Sym2>&& m);  // shape (N, 3)

// The values of a 1-D (or (N,1)) array as a vector.
std::vector<double> to_vector(const DoubleArray& a);

}  // namespace anisometric::python
