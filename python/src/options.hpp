#pragma once
// Keyword options of the module's functions, read from **kwargs so that an unknown name, a
// duplicate (an option and its alias), a wrong type or a non-finite number is a ValueError
// naming the function and the option, with the list of known options.
// Inputs: a function name, its keyword arguments and the accepted names. Throws
// std::invalid_argument (Python ValueError) naming the option.
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <vector>

namespace anisometric::python {

namespace py = pybind11;

// One known option: its name and aliases (e.g. {"target", "target_complexity"}).
struct OptionName {
  std::vector<std::string> names;
};

class Options {
 public:
  // Throws std::invalid_argument for a keyword that is none of `known` (or an alias given
  // together with its option).
  Options(std::string function, const py::kwargs& kwargs, std::vector<OptionName> known);

  bool has(const std::string& name) const { return static_cast<bool>(find(name)); }
  // The object given for `name` (or an alias), or nullptr (None and options the function does
  // not take count as not given).
  py::handle find(const std::string& name) const;
  std::optional<double> number(const std::string& name) const;  // finite, or "inf" when allow_inf
  std::optional<double> number_or_inf(const std::string& name) const;
  std::optional<int> integer(const std::string& name) const;
  std::optional<std::string> text(const std::string& name) const;
  // "<function>: <message>" as std::invalid_argument
  [[noreturn]] void fail(const std::string& message) const;

 private:
  std::optional<double> read_number(const std::string& name, bool allow_inf) const;
  std::string function_;
  std::vector<OptionName> known_;
  std::vector<std::pair<std::string, py::object>> given_;  // canonical name -> value
};

}  // namespace anisometric::python
