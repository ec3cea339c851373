#pragma once
// What a battery or a sweep runs: worlds x grid x seeds, where the grid is every combination of
// the factors' levels. A battery is a plan without factors (its grid is the one empty
// combination); `formsim sweep` reads its plan from a spec (batch/spec.h).
//
// Runs are in the order world, grid (the first factor varying slowest), seed. A run's output
// directory is its resume key: DIR/runs/<world>/seed-<s> for a plan without factors,
// DIR/runs/<world>/<key=level,...>/seed-<s> otherwise.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "batch/arg_error.h"
#include "batch/job.h"
#include "core/diagnostics.h"

namespace formsim::batch {

struct Factor {
  std::string key;                  // a world --set key: "camera.effects.read_noise_dn"
  std::vector<std::string> levels;  // --set values as YAML text ("10", "vision", "[1, 0, 0]")
  SourceLocation loc;               // of the key in the spec (empty for a plan built in code)
  std::vector<SourceLocation> level_locs;
};

struct Plan {
  std::filesystem::path file;  // the sweep spec it was read from (empty for a battery)
  std::string name;            // the sweep's name (empty for a battery)
  std::vector<std::filesystem::path> worlds;
  std::vector<int> seeds;
  std::vector<std::string> sets;                     // "dotted.key=value", fixed for every run
  std::vector<Factor> factors;                       // in spec order; none for a battery
  std::vector<SourceLocation> world_locs, set_locs;  // where the spec named them (spec only)

  bool is_battery() const { return factors.empty(); }
};

// "battery" or "sweep": the command that runs the plan, in messages and reports.
const char* tool_name(const Plan& plan);

// The plan of `formsim battery`: each world (sorted by name) x seeds 1..seeds, every run with
// `sets`. Throws ArgError for seeds < 1.
Plan battery_plan(std::vector<std::filesystem::path> worlds, int seeds,
                  std::vector<std::string> sets);

// PATHs (world files, or directories whose *.yaml are taken, non-recursively) -> world files,
// sorted by world name, duplicates of one file dropped. Throws ArgError.
std::vector<std::filesystem::path> expand_world_paths(const std::vector<std::string>& paths);

// One run of a plan.
struct Point {
  std::size_t world = 0;            // index into plan.worlds
  std::vector<std::size_t> levels;  // per factor, an index into its levels
  int seed = 0;
};

// Every combination of level indices, the first factor varying slowest ({{}} without factors).
std::vector<std::vector<std::size_t>> grid_of(const Plan& plan);
std::vector<Point> expand_plan(const Plan& plan);
// The fixed overrides, then one per factor.
std::vector<std::string> overrides_of(const Plan& plan, const Point& point);
// Per factor, the text of the point's level.
std::vector<std::string> level_texts(const Plan& plan, const Point& point);
// "camera.effects.read_noise_dn=10,perception=vision": characters other than [A-Za-z0-9._+=,-]
// become '_', and a hash of the exact text is appended when that changed it or it is long.
std::string combination_dir_name(const Plan& plan, const std::vector<std::size_t>& levels);
// runs/<world>/[<combination>/]seed-<s>, relative to the output directory.
std::filesystem::path run_dir_of(const Plan& plan, const Point& point);
// "key=level, key=level" (progress lines, failed-run tables).
std::string levels_label(const Plan& plan, const std::vector<std::string>& levels);

// The plan's runs as pool jobs, their directories under `out`, in plan order.
std::vector<Job> jobs_of(const Plan& plan, const std::filesystem::path& out);

}  // namespace formsim::batch
