#include "batch/report_parts.h"

#include <map>
#include <optional>

#include "batch/report_text.h"

namespace formsim::batch::parts {

std::string outcome_md(const Totals& t, int successes) {
  std::string md;
  if (t.interrupted) md += " (interrupted)";
  md += ", " + std::to_string(successes) + " successful, " + std::to_string(t.done - successes) +
        " failed. ";
  return md;
}

std::string overrides_md(const std::vector<std::string>& sets, const char* none, const char* lead,
                         const char* prefix) {
  if (sets.empty()) return none;
  std::string md = lead;
  for (const auto& s : sets) {
    md += " `";
    md += prefix;
    md += s;
    md += "`";
  }
  md += ".";
  return md;
}

namespace {
// The distinct (model, robot-size) pairs of the runs, by name.
std::map<std::string, std::optional<double>> robots_of(const std::vector<RunRow>& runs) {
  std::map<std::string, std::optional<double>> robots;
  for (const auto& r : runs)
    if (!r.robot_model.empty()) robots.emplace(r.robot_model, r.robot_size_m);
  return robots;
}
}  // namespace

std::string robots_md(const std::vector<RunRow>& runs) {
  const auto robots = robots_of(runs);
  if (robots.empty()) return "";
  std::string md = robots.size() == 1 ? " Robot:" : " Robots:";
  bool first = true;
  for (const auto& [name, size] : robots) {
    md += first ? " `" : ", `";
    first = false;
    md += name + "`";
    if (size) md += " (robot-size " + fixed(*size, 2) + " m)";
  }
  return md + ".";
}

Json robots_json(const std::vector<RunRow>& runs) {
  Json list = Json::array();
  for (const auto& [name, size] : robots_of(runs)) {
    Json r;
    r["name"] = name;
    r["size_m"] = size ? Json(*size) : Json(nullptr);
    list.push_back(r);
  }
  return list;
}

std::string wall_time_md(const char* title, const Totals& t, const Times& times) {
  std::string md = "\n\n";
  md += title;
  md += " wall time " + duration_text(t.wall_s) + " (" + std::to_string(t.jobs) +
        " workers at once); the workers simulated " + fixed(times.sim_s, 1) + " s in " +
        fixed(times.wall_s, 1) + " s";
  if (times.wall_s > 0) md += " (real-time factor " + fixed(times.sim_s / times.wall_s, 2) + ")";
  return md;
}

void add_run_counts(Json& j, const Totals& t, const Times& times) {
  j["runs_planned"] = t.planned;
  j["runs_done"] = t.done;
  j["runs_failed"] = t.failed;
  j["runs_skipped_existing"] = t.skipped;
  j["interrupted"] = t.interrupted;
  j["wall_seconds"] = t.wall_s;
  j["sim_seconds"] = times.sim_s;
  j["worker_wall_seconds"] = times.wall_s;
  j["real_time_factor"] = times.wall_s > 0 ? Json(times.sim_s / times.wall_s) : Json(nullptr);
}

}  // namespace formsim::batch::parts
