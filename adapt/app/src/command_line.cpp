#include "anisometric/adapt/app/command_line.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <stdexcept>

#include "anisometric/adapt/remesh/gmsh_session.hpp"

namespace anisometric::cli {

void add_threads_option(CLI::App& app, int& threads) {
  app.add_option("--threads", threads, "threads of the per-vertex stages (0: all cores); results do not depend on it")
      ->capture_default_str()
      ->check(CLI::Range(0, 4096));
}

void refuse_empty_values(const CLI::App& app) {
  for (const CLI::Option* o : app.get_options()) {
    if (o->count() == 0 || o->get_type_size_min() == 0) continue;  // not given, or a flag
    for (const std::string& v : o->results())
      if (v.empty()) throw CLI::ValidationError(o->get_name() + ": empty value");
  }
}

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const char* command) {
  try {
    app.parse(argc, argv);
    refuse_empty_values(app);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << command << ": " << e.what() << " (see --help)\n";  // bad arguments: one line, status 2
    return 2;
  }
  return std::nullopt;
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
