#pragma once
// `formsim sweep SPEC.yaml`: a grid of world overrides (factors) x worlds x seeds, each run a
// `formsim run` worker of the battery's pool (eval/battery.h: processes, progress, resume, failed
// rows), then runs.csv, report.json and report.md with per-level tables and 95 % intervals.
//
// A spec, strict like a world file (unknown keys, bad types: file:line:col errors, all in one
// pass):
//
//   name: noise                                  # optional, default: the file's stem
//   worlds: [../worlds/demo-diamond-n4.yaml]      # relative to the spec file
//   seeds: 5                                     # seeds 1..5, or a list [1, 2, 7]
//   set: {duration.max_sim_s: 60}                # fixed overrides of every run (optional)
//   factors:                                     # every combination of every factor's levels
//     camera.effects.read_noise_dn: [0, 10, 20, 30, 40]
//     perception: [vision, oracle]
//
// Runs = worlds x grid x seeds, in that order (the first factor varies slowest). A run's output
// directory, DIR/runs/<world>/<key=level,...>/seed-<s>, is its resume key.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "eval/battery.h"

namespace formsim::eval {

// ---------------------------------------------------------------------------------------------
// Statistics

// Inverse of the standard normal CDF, p in (0, 1).
double normal_quantile(double p);
// The CDF of Student's t with df > 0 degrees of freedom (by the regularised incomplete beta).
double student_t_cdf(double t, double df);
// Its inverse, p in (0, 1): student_t_quantile(0.975, 4) = 2.776.
double student_t_quantile(double p, double df);

struct Interval {
  double lo = 0, hi = 0;
};

// Wilson score interval of a proportion, successes of n (n >= 1), two-sided at `confidence`.
Interval wilson_interval(int successes, int n, double confidence = 0.95);

// Mean with a two-sided Student-t interval (n - 1 degrees of freedom): lo/hi for n >= 2 only,
// mean for n >= 1.
struct MeanInterval {
  int n = 0;
  std::optional<double> mean, lo, hi;
};
MeanInterval mean_t_interval(const std::vector<double>& values, double confidence = 0.95);

// ---------------------------------------------------------------------------------------------
// The spec

struct SweepFactor {
  std::string key;                  // a world --set key: "camera.effects.read_noise_dn"
  std::vector<std::string> levels;  // --set values as YAML text ("10", "vision", "[1, 0, 0]")
  SourceLocation loc;               // of the key
  std::vector<SourceLocation> level_locs;
};

struct SweepSpec {
  std::filesystem::path file;
  std::string name;
  std::vector<std::filesystem::path> worlds;  // resolved against the spec's directory
  std::vector<SourceLocation> world_locs;
  std::vector<int> seeds;
  std::vector<std::string> sets;  // "dotted.key=value", fixed for every run
  std::vector<SourceLocation> set_locs;
  std::vector<SweepFactor> factors;  // in file order
};

// Parses a spec's text (`file` names it in diagnostics and anchors relative world paths).
// Checks keys, types, that world files exist and have distinct names, distinct seeds and
// levels, no factor also in `set`; with check_overrides, also validate_sweep_overrides() on what
// parsed. Every error goes to diags, sorted by place; nullopt if any.
std::optional<SweepSpec> parse_sweep_spec(const std::string& text,
                                          const std::filesystem::path& file, Diagnostics& diags,
                                          bool check_overrides = false);
std::optional<SweepSpec> load_sweep_spec(const std::filesystem::path& file, Diagnostics& diags,
                                         bool check_overrides = false);

// Loads every world with the fixed overrides, then with each factor level added, so that a
// misspelt key or a bad value fails before anything runs. Errors caused by an override are
// located at the spec entry that made it (a factor's key when every level fails alike, else
// the level); errors in a world file itself keep their place. Returns diags' ok-ness.
bool validate_sweep_overrides(const SweepSpec& spec, Diagnostics& diags);

// One run of the sweep.
struct SweepPoint {
  std::size_t world = 0;            // index into spec.worlds
  std::vector<std::size_t> levels;  // per factor, an index into its levels
  int seed = 0;
};

std::vector<SweepPoint> expand_sweep(const SweepSpec& spec);
// The fixed overrides, then one per factor.
std::vector<std::string> overrides_of(const SweepSpec& spec, const SweepPoint& point);
// "camera.effects.read_noise_dn=10,perception=vision": characters other than [A-Za-z0-9._+=,-]
// become '_', and a hash of the exact text is appended when that changed it or it is long.
std::string combination_dir_name(const SweepSpec& spec, const std::vector<std::size_t>& levels);
// runs/<world>/<combination>/seed-<s>, relative to the output directory.
std::filesystem::path run_dir_of(const SweepSpec& spec, const SweepPoint& point);

// ---------------------------------------------------------------------------------------------
// Rows and reports

struct SweepRun {
  BatteryRun run;
  std::vector<std::string> levels;  // per factor, the level's text
};

// A row of a report table: the runs at one level of a factor, or at one grid combination.
struct SweepCell {
  std::vector<std::string> levels;  // one per factor of the table
  int runs = 0, successes = 0;
  std::optional<Interval> success_ci;       // Wilson; none for 0 runs
  MeanInterval ft2_m;                       // first phase, over the successful runs
  MeanInterval pct_in_formation_after_ft2;  // over the successful runs
  MeanInterval detection_recall;            // over the runs that report it
  MeanInterval detection_precision;         // over the runs that report it
  MeanInterval bearing_error_rad_rms;       // over the runs that report it
};

struct SweepTable {
  std::string world;                 // its runs' world
  std::vector<std::size_t> factors;  // one factor (marginal over the others) or all (the grid)
  std::vector<SweepCell> cells;      // in level / grid order, levels without runs included
};

// Per world: one table per factor, then the full grid when there are two or more factors.
std::vector<SweepTable> sweep_tables(const SweepSpec& spec, const std::vector<SweepRun>& runs);

struct SweepTotals {
  int jobs = 0;
  int planned = 0, done = 0, failed = 0, skipped = 0;
  bool interrupted = false;
  double wall_s = 0;  // of this invocation
};

// world, seed, one column per factor (its key), perception (left out when a factor is named
// so), success, failure_reason, ft2_1_m..ft2_K_m, pct_in_formation_after_ft2,
// detection_precision, detection_recall, bearing_error_rad_rms, centroid_error_px_rms, sim_s,
// wall_s. Empty cells for nulls.
std::string sweep_runs_csv(const SweepSpec& spec, const std::vector<SweepRun>& runs);
std::string sweep_report_json(const SweepSpec& spec, const std::vector<SweepRun>& runs,
                              const SweepTotals& totals);
std::string sweep_report_md(const SweepSpec& spec, const std::vector<SweepRun>& runs,
                            const SweepTotals& totals);

struct SweepOptions {
  SweepSpec spec;  // validated
  int jobs = 2;
  std::filesystem::path out;
  std::filesystem::path exe = "/proc/self/exe";
  bool quiet = false;
};

// Runs what is not done yet, then writes out/runs.csv, report.json and report.md atomically.
// Returns 0 when every run is done, 130 when interrupted (see run_pool). Throws BatteryArgError
// for bad options, formsim::Error on I/O errors.
int run_sweep(const SweepOptions& options);

}  // namespace formsim::eval
