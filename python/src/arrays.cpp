#include "arrays.hpp"

#include <cmath>
#include <stdexcept>
#include <type_traits>

#include <fmt/format.h>

namespace anisometric::python {

namespace {
std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}
}  // namespace

void check_shape(const DoubleArray& a, const std::string& what, std::size_t rows, std::size_t cols,
                 const std::string& rows_name) {
  const bool ok = cols == 0 ? (a.ndim() == 1 && static_cast<std::size_t>(a.shape(0)) == rows)
                            : (a.ndim() == 2 && static_cast<std::size_t>(a.shape(0)) == rows &&
                               static_cast<std::size_t>(a.shape(1)) == cols);
  if (ok) return;
  const std::string want = cols == 0 ? fmt::format("({},)", rows) : fmt::format("({}, {})", rows, cols);
  throw std::invalid_argument(
      fmt::format("{} must have shape {} for {} {}, got {}", what, want, rows, rows_name, shape_text(a)));
}

void check_finite(const DoubleArray& a, const std::string& what, const std::string& row_name) {
  const double* d = a.data();
  const std::size_t n = static_cast<std::size_t>(a.size());
  const std::size_t width = a.ndim() >= 2 ? static_cast<std::size_t>(a.size() / std::max<py::ssize_t>(a.shape(0), 1)) : 1;
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(d[i]))
      throw std::invalid_argument(fmt::format("{}: {} {} has a non-finite value ({})", what, row_name, i / width, d[i]));
}

std::span<const Sym2> metric_view(const DoubleArray& a, const std::string& what, std::size_t vertices) {
  static_assert(std::is_standard_layout_v<Sym2> && sizeof(Sym2) == 3 * sizeof(double));
  check_shape(a, what, vertices, 3);
  check_finite(a, what);
  const auto* m = reinterpret_cast<const Sym2*>(a.data());
  for (std::size_t v = 0; v < vertices; ++v)
    if (!(m[v].a > 0 && m[v].c > 0 && m[v].det() > 0))
      throw std::invalid_argument(fmt::format(
          "{}: vertex {} is not SPD (m11 = {}, m12 = {}, m22 = {}): a metric must be symmetric positive definite "
          "(enforce_spd makes it so)",
          what, v, m[v].a, m[v].b, m[v].c));
  return {m, vertices};
}

py::array_t<double> to_numpy(std::vector<double>&& v, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<double>(std::move(v));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>(shape, owned->data(), free_when_done);
}

py::array_t<double> to_numpy(std::vector<Sym2>&& m) {
  auto* owned = new std::vector<Sym2>(std::move(m));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<Sym2>*>(p); });
  const auto n = static_cast<py::ssize_t>(owned->size());
  return py::array_t<double>({n, py::ssize_t{3}}, reinterpret_cast<const double*>(owned->data()), free_when_done);
}

std::vector<double> to_vector(const DoubleArray& a) { return {a.data(), a.data() + a.size()}; }

}  // namespace anisometric::python
