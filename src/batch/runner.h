#pragma once
// `formsim battery` and `formsim sweep` are one runner: a plan's runs that are not done yet go
// through the worker pool, then write_reports() rebuilds runs.csv, report.json and report.md
// from DIR/runs/. Resumable (a run whose summary.json parses is not run again) and
// deterministic in which runs exist and in the order of every report (world, grid, seed).
#include <filesystem>
#include <string>
#include <vector>

#include "batch/paper_tables.h"
#include "batch/plan.h"
#include "batch/pool.h"

namespace formsim::batch {

struct RunOptions {
  int jobs = 2;
  std::filesystem::path out;
  WorkerCommand command;  // a job -> the worker's argv (src/app: `formsim run`)
  PaperTables paper;      // what a battery's report.md sets its worlds beside
  bool quiet = false;     // no progress lines
};

// Runs what is not done yet, then writes out/runs.csv, out/report.json and out/report.md.
// Returns 0 when every run is done, 130 when SIGINT or SIGTERM stopped it (no new workers after
// the first, running workers terminated after the second). Throws ArgError for bad options
// (jobs < 1, a plan without runs), formsim::Error on I/O errors.
int run_plan(const Plan& plan, const RunOptions& options);

// Creates `out` (throws formsim::Error) and, unless quiet, warns when out/report.json was made
// with other fixed overrides (report[section][key]): the runs already there are kept as they are,
// so a resumed battery or sweep would mix both.
void prepare_out_dir(const std::filesystem::path& out, const std::string& tool, const char* section,
                     const char* key, const std::vector<std::string>& sets, bool quiet);

}  // namespace formsim::batch
