#include "app/report_command.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>

extern char** environ;

namespace formsim::app {

namespace fs = std::filesystem;

std::optional<fs::path> find_report_script(const fs::path& exe, std::vector<fs::path>* searched) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("FORMSIM_REPORT_SCRIPT"); env && *env) {
    candidates.emplace_back(env);
  } else if (!exe.empty()) {
    std::error_code ec;
    fs::path e = fs::canonical(exe, ec);
    if (ec) e = fs::absolute(exe, ec);
    const fs::path bin = e.parent_path();
    candidates.push_back((bin / ".." / ".." / "python" / "formsim-report.py").lexically_normal());
    candidates.push_back(
        (bin / ".." / "share" / "formsim" / "python" / "formsim-report.py").lexically_normal());
  }
  if (searched) *searched = candidates;
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c;
  }
  return std::nullopt;
}

int make_report(const fs::path& dir, bool quiet, const std::string& tool) {
  std::vector<fs::path> searched;
  const auto script = find_report_script("/proc/self/exe", &searched);
  if (!script) {
    std::cerr << tool << ": error: cannot find the report script (formsim-report.py); looked at";
    for (const auto& p : searched) std::cerr << ' ' << p.string();
    std::cerr << "; set FORMSIM_REPORT_SCRIPT\n";
    return 1;
  }
  const char* env_python = std::getenv("FORMSIM_PYTHON");
  // Debian's python3-matplotlib is for /usr/bin/python3; a python3 earlier on PATH (pyenv, a
  // virtual environment) may lack it.
  std::string python = "python3";
  std::error_code ec;
  if (env_python && *env_python)
    python = env_python;
  else if (fs::exists("/usr/bin/python3", ec))
    python = "/usr/bin/python3";
  std::vector<std::string> args = {python, script->string(), dir.string()};
  if (quiet) args.emplace_back("--quiet");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ);
  if (err != 0) {
    std::cerr << tool << ": error: cannot run " << python << ": " << std::strerror(err)
              << " (the report needs python3-matplotlib and python3-numpy; ./scripts/setup "
                 "installs them)\n";
    return 1;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      std::cerr << tool << ": error: waitpid: " << std::strerror(errno) << '\n';
      return 1;
    }
  }
  if (WIFEXITED(status)) {
    const int rc = WEXITSTATUS(status);
    if (rc == 127) {  // posix_spawnp's child could not exec
      std::cerr << tool << ": error: cannot run " << python
                << " (the report needs python3-matplotlib and python3-numpy; ./scripts/setup "
                   "installs them)\n";
      return 1;
    }
    return rc == 0 || rc == 2 ? rc : 1;
  }
  std::cerr << tool << ": error: the report script was killed by signal "
            << (WIFSIGNALED(status) ? WTERMSIG(status) : 0) << '\n';
  return 1;
}

int report_after(int rc, bool want, const fs::path& dir, bool quiet, const std::string& tool) {
  if (!want || rc != 0) return rc;
  if (make_report(dir, quiet, tool) != 0) {
    std::cerr << tool << ": warning: the HTML report of " << dir.string()
              << " failed (above); the other outputs are written and the exit status is the "
                 "command's; make it again with `formsim report "
              << dir.string() << "`\n";
  }
  return rc;
}

}  // namespace formsim::app
