#pragma once
// What the three commands (metric, adapt, study) share on the command line: the refusal of
// empty option values, and the one mapping of a failure to a line on stderr and an exit
// status: 2 for bad input (std::invalid_argument, including SettingsError), 1 for a run
// that failed (the mesher, the file system, ...), 0 otherwise; and the --threads option.
// Inputs: a CLI11 app and argv. Throws nothing: parse errors become the exit status 2 and a one-
// line message; run_reporting maps exceptions to exit statuses.
#include <functional>
#include <optional>

namespace CLI {
class App;
}

namespace anisometric::cli {

// Throws CLI::ValidationError naming the first option given with an empty value
// (`--domain ''`): an empty value is never the default.
void refuse_empty_values(const CLI::App& app);

// --threads N (0..4096, 0 = all cores, the default) into `threads`; apply it with
// set_thread_count (parallel.hpp) after parsing. Results do not depend on it.
void add_threads_option(CLI::App& app, int& threads);

// Parses the command line (empty values refused). Returns the exit status when the command
// is done already: 0 after --help, 2 after a bad argument (one line on stderr); nullopt to go on.
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const char* command);

// Runs `body` and returns its status; an exception becomes one line on stderr,
// "<command>: <what>", and the status above.
int run_reporting(const char* command, const std::function<int()>& body);

}  // namespace anisometric::cli
