// The `anisometric` program: dispatch on the sub-command.
#include <cstdio>
#include <cstring>
#include <string>

#include "anisometric/adapt/app/commands.hpp"

namespace {
void usage(std::FILE* out) {
  std::fprintf(out,
               "anisometric %s: optimal anisotropic metrics and triangle meshes (J.-M. Mirebeau's thesis)\n"
               "usage: anisometric <command> [options]   (anisometric <command> --help for details)\n"
               "commands:\n"
               "  metric   the shape matrix of the optimal metric at one point, from its derivatives (JSON)\n"
               "  adapt    adapt a mesh to a function, a test case, or a user's mesh and nodal field\n"
               "  study    convergence studies of PDE solutions over several triangle counts\n"
               "  measure  the four interpolation errors of a known function on a given mesh (JSON)\n"
               "  --help, --version\n"
               "examples:\n"
               "  anisometric metric --norm L2 --degree 2 --derivatives 6,0,-6,0\n"
               "  anisometric adapt --case reference --norm H1 --degree 2 --target 2000 --out out\n"
               "  anisometric study --case interior_layer --norm H1 --degree 1 --targets 1000,4000,16000\n",
               ANISOMETRIC_VERSION);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    usage(stdout);
    return 0;
  }
  if (cmd == "--version") {
    std::printf("anisometric %s\n", ANISOMETRIC_VERSION);
    return 0;
  }
  if (cmd == "adapt") return anisometric::cli::run_adapt_command(argc - 1, argv + 1);
  if (cmd == "metric") return anisometric::cli::run_metric_command(argc - 1, argv + 1);
  if (cmd == "study") return anisometric::cli::run_study_command(argc - 1, argv + 1);
  if (cmd == "measure") return anisometric::cli::run_measure_command(argc - 1, argv + 1);
  std::fprintf(stderr, "anisometric: unknown command '%s'\n", cmd.c_str());
  usage(stderr);
  return 2;
}
