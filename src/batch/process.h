#pragma once
// Running a cluster's command-line tools (sbatch, squeue, scontrol, scancel) as child processes:
// argv executed directly (execvp, no shell, so no argument is ever re-parsed), stdout and stderr
// captured.
#include <string>
#include <vector>

namespace formsim::batch {

struct ProcessResult {
  bool started = false;  // false: the program could not be executed (`error` says why)
  int status = -1;       // exit status; 128 + N when killed by signal N
  std::string out, err, error;
};

// Runs argv[0] (searched in PATH) with argv, stdin from /dev/null, the signal mask of before
// the pool's blocking (SIGINT and SIGTERM unblocked), in its own process group so that a
// terminal's ^C reaches only formsim. Throws formsim::Error when it cannot fork.
ProcessResult run_process(const std::vector<std::string>& argv);

// Whether `program` is found in PATH (or is an executable path).
bool program_exists(const std::string& program);

}  // namespace formsim::batch
