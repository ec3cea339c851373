#pragma once
// Running the formsim binary as a user would, from tests: a shell command's status and output,
// whole files, and fresh scratch directories (support/scratch_dir.h).
#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/scratch_dir.h"

namespace formsim::testing {

struct ShellResult {
  int status;
  std::string output;  // stdout and stderr
};

inline ShellResult sh(const std::string& cmd) {
  ShellResult r{0, {}};
  std::string full = cmd;
  full += " 2>&1";
  FILE* p = popen(full.c_str(), "r");
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) r.output.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace formsim::testing
