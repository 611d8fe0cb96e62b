#pragma once
// Runs the `anisometric` executable from tests: exit status, stdout and stderr; reads its CSV output.
// Inputs: the program's arguments (a shell command line) and a scratch folder. Throws
// std::filesystem::filesystem_error when the folder cannot be created; a program killed by a
// signal gives status -1.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace anisometric::test {

struct Run {
  int status = 0;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One folder per process: CTest runs the test cases in parallel processes.
inline std::filesystem::path process_tmp(const std::string& prefix) {
  return std::filesystem::path(ANISOMETRIC_TEST_TMP) / (prefix + "-" + std::to_string(::getpid()));
}

inline Run run_anisometric(const std::string& args, const std::filesystem::path& tmp) {
  std::filesystem::create_directories(tmp);
  const std::filesystem::path o = tmp / "stdout.txt", e = tmp / "stderr.txt";
  const std::string cmd = std::string(ANISOMETRIC_EXE) + " " + args + " > " + o.string() + " 2> " + e.string();
  const int raw = std::system(cmd.c_str());
  Run r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(o);
  r.err = slurp(e);
  return r;
}

// The rows of a CSV file with a header line (study.csv), each by column name.
inline std::vector<std::map<std::string, std::string>> csv_rows(const std::filesystem::path& csv) {
  std::stringstream in(slurp(csv));
  auto split = [](const std::string& line) {
    std::vector<std::string> v;
    std::stringstream ss(line);
    std::string item;
    while (std::getline(ss, item, ',')) v.push_back(item);
    if (!line.empty() && line.back() == ',') v.emplace_back();
    return v;
  };
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    std::map<std::string, std::string>& row = rows.emplace_back();
    for (std::size_t i = 0; i < head.size() && i < cells.size(); ++i) row[head[i]] = cells[i];
  }
  return rows;
}

}  // namespace anisometric::test
