#pragma once
// Pieces that the battery's and the sweep's reports share (internal to the report stack).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "batch/aggregate.h"
#include "batch/reports.h"

namespace formsim::batch::parts {

using Json = nlohmann::ordered_json;

// "[ (interrupted)], S successful, F failed. "
std::string outcome_md(const Totals& t, int successes);
// `none` without sets, else `lead` and each set as " `<prefix><set>`", then ".".
std::string overrides_md(const std::vector<std::string>& sets, const char* none, const char* lead,
                         const char* prefix);
// " Robot: `pioneer2dx` (robot-size 0.44 m)." naming each robot model the runs' summaries name
// (" Robots: ..., ..." for several); "" when none does.
std::string robots_md(const std::vector<RunRow>& runs);
// The same as a list of {"name", "size_m"}.
Json robots_json(const std::vector<RunRow>& runs);
// "\n\n<title> wall time 3m07s (2 workers at once); the workers simulated X s in Y s[ (real-time
// factor Z)]"
std::string wall_time_md(const char* title, const Totals& t, const Times& times);
// runs_planned ... real_time_factor, appended to `j` in that order.
void add_run_counts(Json& j, const Totals& t, const Times& times);

}  // namespace formsim::batch::parts
