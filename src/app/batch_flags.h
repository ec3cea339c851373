#pragma once
// The flags that `formsim battery` and `formsim sweep` share beyond their plan: the task list
// (--list-tasks, --task, --task-range, --task-from-env, --chunk) and the backend (--backend
// local|slurm and the Slurm options), and what the command does with them once its plan is made.
// How the runs are run: persistent workers (`formsim worker`), or --process-per-run. Also
// `formsim run-task DIR` (an array task: its chunk of DIR/plan.json) and `formsim collect
// DIR`.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "batch/plan.h"
#include "batch/runner.h"

namespace formsim::app {

struct BatchFlags {
  bool list_tasks = false;
  std::string task, task_range;
  CLI::Option* task_from_env_opt = nullptr;
  std::string task_from_env;  // the variable; empty: the first of the known ones that is set
  std::size_t chunk = 1;
  bool process_per_run = false;  // a `formsim run` process per run, not persistent workers
  std::string backend = "local";
  batch::SlurmOptions slurm;
  std::string formsim_bin;
};

void add_task_flags(CLI::App* cmd, BatchFlags& f);
// Whether the flags run the whole plan, writing its reports: no --list-tasks, no task selection.
bool runs_whole_plan(const BatchFlags& f);
// add_task_flags() and the backend's.
void add_batch_flags(CLI::App* cmd, BatchFlags& f);

// Lists the tasks (stdout), or runs the selected tasks, or the whole plan through the chosen
// backend. `o` holds the rest (out, jobs, paper, command, quiet). Returns the exit status; bad
// flags: 2 with "formsim <tool>: error: ...".
int run_batch(const batch::Plan& plan, const BatchFlags& f, batch::RunOptions o);

struct RunTaskArgs {
  std::string out;
  int jobs = 1;
  bool quiet = false;
  BatchFlags tasks;
};
int run_task_command(const RunTaskArgs& a);

struct CollectArgs {
  std::string out;
  bool quiet = false;
};
int collect_command(const CollectArgs& a);

}  // namespace formsim::app
