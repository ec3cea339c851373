#pragma once
// `formsim battery` and `formsim sweep` are one runner: a plan's runs that are not done yet go
// through a backend (the local worker pool, or a Slurm array), then write_reports() rebuilds
// runs.csv, report.json and report.md from DIR/runs/. Resumable (a run whose summary.json parses
// is not run again) and deterministic in which runs exist and in the order of every report
// (world, grid, seed). The plan is a numbered task list (batch/tasks.h): task K is its K-th run.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "batch/paper_tables.h"
#include "batch/plan.h"
#include "batch/plan_file.h"
#include "batch/pool.h"
#include "batch/slurm_backend.h"
#include "batch/tasks.h"

namespace formsim::batch {

enum class Backend { local, slurm };

struct RunOptions {
  int jobs = 2;
  std::filesystem::path out;
  WorkerCommand command;               // a job -> the worker's argv (src/app: `formsim run`)
  std::vector<std::string> server;     // a persistent worker's argv; empty: a process per job
  PaperTables paper;                   // what a battery's report.md sets its worlds beside
  std::filesystem::path paper_tables;  // where they came from (kept in DIR/plan.json)
  bool quiet = false;                  // no progress lines
  // Only these tasks, through the local pool, and no reports (many such runs may share DIR;
  // `formsim collect DIR` writes the reports).
  std::optional<TaskRange> tasks;
  Backend backend = Backend::local;
  SlurmOptions slurm;
};

// Runs what is not done yet, then writes out/runs.csv, out/report.json and out/report.md
// (with DIR/plan.json first and DIR/invocation.json before the reports). Returns 0 when every
// run is done, 130 when SIGINT or SIGTERM stopped it (no new workers after the first, running
// workers terminated after the second; the Slurm array cancelled). Throws ArgError for bad
// options (jobs < 1, a plan without runs, no sbatch), formsim::Error on I/O errors.
int run_plan(const Plan& plan, const RunOptions& options);

// Runs tasks `range` of `jobs` through the local pool, no reports. 0 when they are done
// (successful or failed), 130 when interrupted.
int run_tasks(const std::vector<Job>& jobs, TaskRange range, const PoolOptions& pool);

// `formsim collect DIR`: the reports of DIR/plan.json's runs from what DIR/runs/ holds, with the
// invocation fields of DIR/invocation.json (zeros without one), byte-identical to what the
// battery or sweep that wrote it would write for the same finished runs. Lists the tasks that
// are missing or failed on stdout. Throws formsim::Error.
Collected collect(const std::filesystem::path& out, bool quiet);

// Creates `out` (throws formsim::Error) and, unless quiet, warns when out/report.json was made
// with other fixed overrides (report[section][key]): the runs already there are kept as they are,
// so a resumed battery or sweep would mix both.
void prepare_out_dir(const std::filesystem::path& out, const std::string& tool, const char* section,
                     const char* key, const std::vector<std::string>& sets, bool quiet);

}  // namespace formsim::batch
