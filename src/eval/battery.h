#pragma once
// `formsim battery`: every world x seed as a separate `formsim run` worker process (at most
// `jobs` at once, each with its own EGL context), then runs.csv, report.json and report.md, the
// last beside the paper's Tables 1-5. Linux only (fork/execve/waitpid, /proc/self/exe).
//
// Resumable: a run whose summary.json exists is not run again. Deterministic in which runs exist
// and in the order of every report (world, then seed).
//
// The worker pool under it (run_pool: processes, progress with ETA, resume, failed rows,
// interrupts) is shared with `formsim sweep` (eval/sweep.h).
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace formsim::eval {

// Bad arguments to the battery (exit status 2); the message is one line.
class BatteryArgError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One world x seed, read back from its summary.json, or the failure of its worker.
struct BatteryRun {
  std::string world;  // the world file's name without its extension
  int seed = 0;
  std::string perception;
  std::vector<std::optional<double>> ft2_m;  // one per formation phase; nullopt: never formed
  std::optional<double> pct_in_formation_after_ft2;
  bool success = false;
  std::string failure_reason;  // empty on success
  std::optional<double> sim_s, wall_s;
  // summary.json's optional "detection" block (absent or null: nullopt).
  std::optional<double> detection_precision, detection_recall;
  std::optional<double> bearing_error_rad_rms, centroid_error_px_rms;
};

// Parses a summary.json (DESIGN.md section 5b). Throws formsim::Error when it is not JSON or lacks
// a required key.
BatteryRun parse_summary(std::string_view json_text, const std::string& world, int seed);

// Mean and sample standard deviation (n - 1); std is nullopt for fewer than 2 values, mean for 0.
struct Stat {
  int n = 0;
  std::optional<double> mean, std;
};
Stat stat_of(const std::vector<double>& values);

struct WorldStats {
  std::string world;
  int runs = 0, successes = 0;
  int phases = 0;                   // the most ft2 entries of any of its runs
  std::vector<Stat> ft2_m;          // per phase, over the successful runs
  Stat pct_in_formation_after_ft2;  // over the successful runs
  double sim_s = 0, wall_s = 0;     // totals over the runs that have them
};

// One entry per world, in order of first appearance (pass runs sorted by world, then seed).
std::vector<WorldStats> aggregate(const std::vector<BatteryRun>& runs);

// A row of the paper's tables (data/paper-tables.json).
struct PaperRow {
  int table = 0;      // 1..5
  std::string key;    // "table1_stability_n4"
  std::string label;  // "line", "circle, 1 out", "diamond → wedge", "line, wall1"
  std::string match;  // what the world name must be, '*' matching any non-empty rest
  std::optional<double> ft2_m, ft2_std, ft2_2_m, ft2_2_std, pct, pct_std;
  int runs = 0;
};

struct PaperTables {
  std::string source;
  double course_m = 19.0;
  double event_at_m = 6.0;
  std::vector<PaperRow> rows;  // tables 1..5, each in the paper's row order
};

// Throws formsim::Error when the text is not the expected JSON.
PaperTables parse_paper_tables(std::string_view json_text);

// The paper row a world stands for, by name: t1-line-n4 -> Table 1 line,
// t3-circle-n6-conductor-out -> Table 3 circle, t4-diamond-to-wedge-n4 -> Table 4 diamond -> wedge,
// t5-diamond-obstacles-n4 -> Table 5 diamond, obstacle field, ... nullptr when none.
const PaperRow* paper_row_for(const PaperTables& paper, const std::string& world);

// Where the paper's tables are when no --paper-tables is given: <dir of each world
// file>/../../data/paper-tables.json, then <exe>/../../../data/paper-tables.json (the build
// tree). The candidates, in order, go to `searched` when given.
std::optional<std::filesystem::path> find_paper_tables(
    const std::vector<std::filesystem::path>& world_files, const std::filesystem::path& exe,
    std::vector<std::filesystem::path>* searched = nullptr);

// PATHs (world files, or directories whose *.yaml are taken, non-recursively) -> world files,
// sorted by world name, duplicates of one file dropped. Throws BatteryArgError.
std::vector<std::filesystem::path> expand_world_paths(const std::vector<std::string>& paths);

// The battery as a whole, for the reports.
struct BatteryTotals {
  int seeds = 0;
  int jobs = 0;
  std::vector<std::string> sets;
  int planned = 0;  // worlds x seeds
  int done = 0;     // rows in runs.csv
  int failed = 0;
  int skipped = 0;  // already had a summary.json
  bool interrupted = false;
  double wall_s = 0;  // of this battery invocation
};

std::string runs_csv(const std::vector<BatteryRun>& runs);
std::string report_json(const std::vector<BatteryRun>& runs,
                        const std::vector<std::filesystem::path>& world_files,
                        const PaperTables& paper, const BatteryTotals& totals);
std::string report_md(const std::vector<BatteryRun>& runs, const PaperTables& paper,
                      const BatteryTotals& totals);

// ---------------------------------------------------------------------------------------------
// The worker pool shared by the battery and the sweep.

// One `formsim run FILE --out DIR --seed SEED -q [--set S]...` worker.
struct PoolJob {
  std::string world;           // the world's name, for rows and progress
  std::filesystem::path file;  // the world file
  int seed = 0;
  std::vector<std::string> sets;  // this run's --set overrides, in order
  std::filesystem::path dir;      // its output directory and resume key: done when
                                  // dir/summary.json parses
  std::string label;              // progress text after the world name ("" for none)
};

struct PoolOptions {
  int jobs = 2;
  std::filesystem::path exe = "/proc/self/exe";
  bool quiet = false;            // no progress lines
  std::string tool = "battery";  // messages read "formsim <tool>: ..."
};

struct PoolOutcome {
  std::vector<std::optional<BatteryRun>> runs;  // per job; nullopt: not done (interrupted)
  int done = 0;                                 // jobs with a row (now or before)
  int failed = 0;                               // of those, unsuccessful
  int skipped = 0;                              // already had a summary.json
  bool interrupted = false;  // SIGINT/SIGTERM stopped it before every job was done
};

// Runs the jobs whose dir/summary.json is missing or garbled, `jobs` at once, each in its own
// process group with stdout and stderr in dir/worker.log (kept when not empty), LP_NUM_THREADS=1
// when jobs > 1 unless set. A worker that crashes, exits non-zero or writes no readable
// summary.json gives a failed row with the reason. Progress goes to stderr: "[done/total] F
// failed, ETA ..." (one line per finished run, or redrawn on a terminal). The first SIGINT or
// SIGTERM stops launching and waits for the running workers; the second terminates them (their
// runs are not done). Throws BatteryArgError for jobs < 1, formsim::Error on I/O errors.
PoolOutcome run_pool(const std::vector<PoolJob>& jobs, const PoolOptions& options);

// Creates `out` (throws formsim::Error) and, unless quiet, warns when out/report.json was made
// with other fixed overrides (report[section][key]): the runs already there are kept as they are,
// so a resumed battery or sweep would mix both.
void prepare_out_dir(const std::filesystem::path& out, const std::string& tool, const char* section,
                     const char* key, const std::vector<std::string>& sets, bool quiet);

// "45s", "3m07s", "2h05m".
std::string duration_text(double seconds);

struct BatteryOptions {
  std::vector<std::filesystem::path> worlds;  // from expand_world_paths
  int seeds = 10;                             // seeds 1..seeds
  int jobs = 2;
  std::filesystem::path out;
  std::vector<std::string> sets;  // passed to every worker as --set
  std::filesystem::path exe = "/proc/self/exe";
  PaperTables paper;
  bool quiet = false;  // no progress lines
};

// Runs what is not done yet, then writes out/runs.csv, out/report.json and out/report.md.
// Returns 0 when every run is done, 130 when SIGINT or SIGTERM stopped it (no new workers after
// the first, running workers terminated after the second). Throws formsim::Error on I/O errors.
int run_battery(const BatteryOptions& options);

}  // namespace formsim::eval
