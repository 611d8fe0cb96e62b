#pragma once
// What the three commands (metric, adapt, study) share on the command line: the refusal of
// empty option values, and the one mapping of a failure to a line on stderr and an exit
// status: 2 for bad input (std::invalid_argument, including SettingsError), 1 for a run
// that failed (the mesher, the file system, ...), 0 otherwise.
#include <functional>

namespace CLI {
class App;
}

namespace anisometric::cli {

// Throws CLI::ValidationError naming the first option given with an empty value
// (`--domain ''`): an empty value is never the default.
void refuse_empty_values(const CLI::App& app);

// Runs `body` and returns its status; an exception becomes one line on stderr,
// "<command>: <what>", and the status above.
int run_reporting(const char* command, const std::function<int()>& body);

}  // namespace anisometric::cli
