#include "options.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace anisometric::python {

Options::Options(std::string function, const py::kwargs& kwargs, std::vector<OptionName> known)
    : function_(std::move(function)), known_(std::move(known)) {
  for (const auto& [key, value] : kwargs) {
    const std::string k = py::str(key);
    const OptionName* match = nullptr;
    for (const OptionName& o : known_)
      for (const std::string& n : o.names)
        if (n == k) match = &o;
    if (!match) {
      std::string names;
      for (const OptionName& o : known_)
        for (const std::string& n : o.names) names += (names.empty() ? "" : ", ") + n;
      fail(fmt::format("unknown option '{}' (known: {})", k, names));
    }
    for (const auto& [canonical, v] : given_)
      if (canonical == match->names.front())
        fail(fmt::format("option '{}' given twice (as '{}' and an alias)", canonical, k));
    given_.emplace_back(match->names.front(), py::reinterpret_borrow<py::object>(value));
  }
}

void Options::fail(const std::string& message) const { throw std::invalid_argument(function_ + ": " + message); }

py::handle Options::find(const std::string& name) const {
  for (const auto& [canonical, v] : given_)
    if (canonical == name && !v.is_none()) return v;
  return nullptr;
}

std::optional<double> Options::read_number(const std::string& name, bool allow_inf) const {
  const py::handle h = find(name);
  if (!h) return std::nullopt;
  double v = 0;
  try {
    if (py::isinstance<py::str>(h) && allow_inf && py::str(h).cast<std::string>() == "inf") return INFINITY;
    if (py::isinstance<py::str>(h) || py::isinstance<py::bool_>(h)) throw py::cast_error();
    v = py::float_(py::reinterpret_borrow<py::object>(h)).cast<double>();
  } catch (const py::error_already_set&) {
    fail(fmt::format("option '{}' must be a number, got {}", name, py::repr(h).cast<std::string>()));
  } catch (const py::cast_error&) {
    fail(fmt::format("option '{}' must be a number, got {}", name, py::repr(h).cast<std::string>()));
  }
  if (std::isnan(v) || (!allow_inf && !std::isfinite(v))) fail(fmt::format("option '{}' must be a finite number, got {}", name, v));
  return v;
}

std::optional<double> Options::number(const std::string& name) const { return read_number(name, false); }
std::optional<double> Options::number_or_inf(const std::string& name) const { return read_number(name, true); }

std::optional<int> Options::integer(const std::string& name) const {
  const py::handle h = find(name);
  if (!h) return std::nullopt;
  if (!py::isinstance<py::int_>(h) || py::isinstance<py::bool_>(h))
    fail(fmt::format("option '{}' must be an integer, got {}", name, py::repr(h).cast<std::string>()));
  return h.cast<int>();
}

std::optional<std::string> Options::text(const std::string& name) const {
  const py::handle h = find(name);
  if (!h) return std::nullopt;
  if (!py::isinstance<py::str>(h))
    fail(fmt::format("option '{}' must be a string, got {}", name, py::repr(h).cast<std::string>()));
  return h.cast<std::string>();
}

}  // namespace anisometric::python
