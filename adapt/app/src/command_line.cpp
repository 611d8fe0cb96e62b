#include "anisometric/adapt/app/command_line.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <stdexcept>

#include "anisometric/adapt/remesh/gmsh_session.hpp"

namespace anisometric::cli {

void refuse_empty_values(const CLI::App& app) {
  for (const CLI::Option* o : app.get_options()) {
    if (o->count() == 0 || o->get_type_size_min() == 0) continue;  // not given, or a flag
    for (const std::string& v : o->results())
      if (v.empty()) throw CLI::ValidationError(o->get_name() + ": empty value");
  }
}

int run_reporting(const char* command, const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::invalid_argument& e) {
    std::cerr << command << ": " << e.what() << "\n";
    return 2;
  } catch (const GmshError& e) {
    std::cerr << command << ": " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << command << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace anisometric::cli
