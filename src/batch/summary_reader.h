#pragma once
// What runs/ holds about a run, as the reports see it: the row read back from the summary.json
// that a `formsim run` worker writes (the output contract of src/io/trial_record.h, described in
// README.md), or the failure that the pool recorded beside it when the worker crashed, exited
// non-zero or wrote no readable summary.json.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "batch/job.h"

namespace formsim::batch {

// One run of a plan, or the failure of its worker.
struct RunRow {
  std::string world;  // the world file's name without its extension
  int seed = 0;
  std::vector<std::string> levels;  // per factor of the plan, the level's text
  std::string perception;
  std::string robot_model;                   // summary.json's robot_model.name; empty when absent
  std::optional<double> robot_size_m;        // ... and its robot-size
  std::vector<std::optional<double>> ft2_m;  // one per formation phase; nullopt: never formed
  std::optional<double> pct_in_formation_after_ft2;
  bool success = false;
  std::string failure_reason;  // empty on success
  std::optional<double> sim_s, wall_s;
  // summary.json's optional "detection" block (absent or null: nullopt).
  std::optional<double> detection_precision, detection_recall;
  std::optional<double> bearing_error_rad_rms, centroid_error_px_rms;
};

// Parses a summary.json. Throws formsim::Error when it is not JSON or lacks a required key.
RunRow parse_summary(std::string_view json_text, const std::string& world, int seed);

// The row of a job from job.dir/summary.json; nullopt when there is none or it does not parse
// (and then `problem` says why).
std::optional<RunRow> read_summary(const Job& job, std::string* problem = nullptr);

// A row with nothing but the job's names and the reason.
RunRow failed_row(const Job& job, std::string reason);

// The failure of a job's worker, kept in job.dir/failure.txt so that the reports can be rebuilt
// from runs/ alone. Throws formsim::Error when it cannot be written.
void record_failure(const Job& job, const std::string& reason);
// A crash of the worker the job ran in, after which the job ran again (batch/pool.h), kept in
// job.dir/worker-crash.txt. Throws formsim::Error when it cannot be written.
void record_worker_crash(const Job& job, const std::string& what);
// Removes both records (before the job runs again).
void clear_failure(const Job& job);
bool has_failure(const Job& job);

// What job.dir holds: the recorded failure (the last attempt failed, whatever it left), else the
// summary.json's row, else nullopt (the run is not done).
std::optional<RunRow> read_run(const Job& job);

}  // namespace formsim::batch
