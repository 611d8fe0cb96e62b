// libFuzzer target: the `anisometric metric` command from its arguments (command_metric.cpp).
// The input is split at NUL bytes into arguments. Output is discarded; a printed "null" (a
// non-finite number in the JSON) is a failure.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "anisometric/adapt/app/commands.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args{"metric"};
  std::string current;
  for (std::size_t i = 0; i < size && args.size() < 16; ++i) {
    if (data[i] == 0) args.push_back(current), current.clear();
    else current.push_back(static_cast<char>(data[i]));
  }
  if (!current.empty()) args.push_back(current);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  std::ostringstream out, err;
  std::streambuf* old_out = std::cout.rdbuf(out.rdbuf());
  std::streambuf* old_err = std::cerr.rdbuf(err.rdbuf());
  const int status = anisometric::cli::run_metric_command(static_cast<int>(argv.size()), argv.data());
  std::cout.rdbuf(old_out), std::cerr.rdbuf(old_err);
  if (status == 0 && out.str().find("null") != std::string::npos) std::abort();
  if (status != 0 && status != 2) std::abort();
  return 0;
}
