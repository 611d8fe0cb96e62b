#pragma once
// Sub-commands of the `anisometric` program. Each takes the arguments after its name
// (argv[0] is the sub-command name), prints to stdout/stderr and returns the exit status.
// Inputs: the command's argv. Throws nothing: every error is an exit status with a message on
// stderr.
namespace anisometric::cli {

int run_metric_command(int argc, char** argv);   // anisometric metric ...  (command_metric.cpp)
int run_adapt_command(int argc, char** argv);    // anisometric adapt ...   (command_adapt.cpp)
int run_study_command(int argc, char** argv);    // anisometric study ...   (command_study.cpp)
int run_measure_command(int argc, char** argv);  // anisometric measure ... (command_measure.cpp)

}  // namespace anisometric::cli
