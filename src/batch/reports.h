#pragma once
// The one report stack of batteries and sweeps: runs.csv, report.json and report.md of a plan's
// runs. A plan without factors gets the battery's layout (per world, beside the paper's Tables
// 1-5), a plan with factors the sweep's (per level and over the grid, with 95 % intervals).
//
// write_reports() rebuilds the three files from what DIR/runs/ holds, so that they can be made
// again at any time from the run directories alone; every battery and sweep ends with it.
#include <filesystem>
#include <string>
#include <vector>

#include "batch/paper_tables.h"
#include "batch/plan.h"
#include "batch/summary_reader.h"

namespace formsim::batch {

// What runs/ cannot tell: the invocation that wrote the reports.
struct Invocation {
  int jobs = 0;     // workers at once
  int skipped = 0;  // runs already done before it
  bool interrupted = false;
  double wall_s = 0;  // its wall time
};

// The plan as a whole, for the reports: the invocation, and what runs/ holds.
struct Totals : Invocation {
  int planned = 0;  // the plan's runs
  int done = 0;     // rows in runs.csv
  int failed = 0;
};

struct Reports {
  std::string runs_csv, report_json, report_md;
};

// The reports of a plan's rows (in plan order); `paper` is used by a battery's only.
Reports render_reports(const Plan& plan, const std::vector<RunRow>& rows, const Totals& totals,
                       const PaperTables& paper);

// What write_reports() found and wrote.
struct Collected {
  std::vector<RunRow> rows;
  Totals totals;
};

// Reads every run of the plan from out/runs/ (read_run: its summary.json or recorded failure;
// runs without either are not done), then writes out/runs.csv, out/report.json and
// out/report.md atomically. Throws formsim::Error on I/O errors.
Collected write_reports(const Plan& plan, const std::filesystem::path& out, const Invocation& inv,
                        const PaperTables& paper);

// The battery's layout. runs.csv: world, seed, perception, ft2_1_m, ft2_2_m,
// pct_in_formation_after_ft2, success, failure_reason, sim_s, wall_s, then ft2_3_m...; empty
// cells for nulls.
std::string battery_runs_csv(const std::vector<RunRow>& runs);
std::string battery_report_json(const Plan& plan, const std::vector<RunRow>& runs,
                                const PaperTables& paper, const Totals& totals);
std::string battery_report_md(const Plan& plan, const std::vector<RunRow>& runs,
                              const PaperTables& paper, const Totals& totals);

// The sweep's layout. runs.csv: world, seed, one column per factor (its key), perception (left
// out when a factor is named so), success, failure_reason, ft2_1_m..ft2_K_m,
// pct_in_formation_after_ft2, detection_precision, detection_recall, bearing_error_rad_rms,
// centroid_error_px_rms, sim_s, wall_s. Empty cells for nulls.
std::string sweep_runs_csv(const Plan& plan, const std::vector<RunRow>& runs);
std::string sweep_report_json(const Plan& plan, const std::vector<RunRow>& runs,
                              const Totals& totals);
std::string sweep_report_md(const Plan& plan, const std::vector<RunRow>& runs,
                            const Totals& totals);

}  // namespace formsim::batch
