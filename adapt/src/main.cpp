// The `anisometric` program: dispatch on the sub-command.
#include <cstdio>
#include <cstring>
#include <string>

#include "anisometric/adapt/commands.hpp"

namespace {
void usage(std::FILE* out) {
  std::fprintf(out,
               "anisometric %s: optimal anisotropic metrics and triangle meshes (J.-M. Mirebeau's thesis)\n"
               "usage: anisometric <command> [options]   (anisometric <command> --help for details)\n"
               "commands:\n"
               "  metric   compute the optimal metric of a function on a mesh\n"
               "  adapt    adapt a mesh to a function, a test case, or a user's mesh and nodal field\n"
               "  study    convergence studies over several triangle counts\n"
               "  --help, --version\n",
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
#ifdef ANISOMETRIC_HAVE_METRIC_COMMAND
  if (cmd == "metric") return anisometric::cli::run_metric_command(argc - 1, argv + 1);
#else
  if (cmd == "metric") {
    std::fprintf(stderr, "anisometric: metric: not built\n");
    return 2;
  }
#endif
#ifdef ANISOMETRIC_HAVE_STUDY_COMMAND
  if (cmd == "study") return anisometric::cli::run_study_command(argc - 1, argv + 1);
#else
  if (cmd == "study") {
    std::fprintf(stderr, "anisometric: study: not built\n");
    return 2;
  }
#endif
  std::fprintf(stderr, "anisometric: unknown command '%s'\n", cmd.c_str());
  usage(stderr);
  return 2;
}
