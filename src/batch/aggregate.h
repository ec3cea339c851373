#pragma once
// Rows -> the statistics that the reports print: per world for a battery, per factor level (and
// over the grid) for a sweep. Means are over the successful runs; detection metrics over the
// runs that report them.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "batch/plan.h"
#include "batch/stats.h"
#include "batch/summary_reader.h"

namespace formsim::batch {

// Simulated and worker wall seconds, totals over the runs that have them.
struct Times {
  double sim_s = 0, wall_s = 0;
};
Times times_of(const std::vector<RunRow>& runs);

struct WorldStats {
  std::string world;
  int runs = 0, successes = 0;
  int phases = 0;                       // the most ft2 entries of any of its runs
  std::vector<Estimate> ft2_m;          // per phase, over the successful runs
  Estimate pct_in_formation_after_ft2;  // over the successful runs
  Times times;
};

// One entry per world, in order of first appearance (pass runs sorted by world, then seed).
std::vector<WorldStats> aggregate(const std::vector<RunRow>& runs);
// The sum of the worlds' times (the battery's totals, summed world by world).
Times times_of(const std::vector<WorldStats>& stats);

// A row of a sweep's table: the runs at one level of a factor, or at one grid combination.
struct SweepCell {
  std::vector<std::string> levels;  // one per factor of the table
  int runs = 0, successes = 0;
  std::optional<Interval> success_ci;   // Wilson; none for 0 runs
  Estimate ft2_m;                       // first phase, over the successful runs
  Estimate pct_in_formation_after_ft2;  // over the successful runs
  Estimate detection_recall;            // over the runs that report it
  Estimate detection_precision;         // over the runs that report it
  Estimate bearing_error_rad_rms;       // over the runs that report it
};

struct SweepTable {
  std::string world;                 // its runs' world
  std::vector<std::size_t> factors;  // one factor (marginal over the others) or all (the grid)
  std::vector<SweepCell> cells;      // in level / grid order, levels without runs included
};

// Per world: one table per factor, then the full grid when there are two or more factors.
std::vector<SweepTable> sweep_tables(const Plan& plan, const std::vector<RunRow>& runs);

}  // namespace formsim::batch
