// The sweep's layout of the reports: per factor level and over the grid, with 95 % intervals.
#include <algorithm>
#include <limits>

#include "batch/aggregate.h"
#include "batch/report_parts.h"
#include "batch/report_text.h"
#include "batch/reports.h"
#include "io/json_num.h"

namespace formsim::batch {
namespace {

using io::json_num;
using parts::Json;

constexpr const char* kStatistics =
    "success rate: Wilson score interval (95 %) over all runs of a level; ft2 (first formation "
    "phase, conductor travel in m) and % in formation after ft2: mean over the successful runs "
    "with a two-sided 95 % Student-t interval (n - 1 degrees of freedom); detection metrics: "
    "mean over the runs that report them, same interval; lo/hi null for fewer than 2 values";

// "2.31 [1.90, 2.72]"; "2.31" for one value; "—" for none. The interval is clipped to [lo, hi]
// of the metric (a t interval knows nothing of a percentage's bounds).
std::string mean_text(const Estimate& m, int decimals, double clip_lo, double clip_hi) {
  if (!m.mean) return "—";
  std::string t = fixed(*m.mean, decimals);
  if (m.lo && m.hi) {
    t += " [";
    t += fixed(std::clamp(*m.lo, clip_lo, clip_hi), decimals);
    t += ", ";
    t += fixed(std::clamp(*m.hi, clip_lo, clip_hi), decimals);
    t += "]";
  }
  return t;
}

std::string success_text(const SweepCell& c) {
  if (c.runs == 0 || !c.success_ci) return "—";
  std::string t = std::to_string(c.successes) + "/" + std::to_string(c.runs) + ": ";
  t += fixed(static_cast<double>(c.successes) / c.runs, 2);
  t += " [";
  t += fixed(c.success_ci->lo, 2);
  t += ", ";
  t += fixed(c.success_ci->hi, 2);
  t += "]";
  return t;
}

Json mean_json(const Estimate& m) {
  Json j;
  j["n"] = m.n;
  j["mean"] = json_num(m.mean);
  j["lo"] = json_num(m.lo);
  j["hi"] = json_num(m.hi);
  return j;
}

Json levels_json(const Plan& plan, const std::vector<std::size_t>& factors,
                 const std::vector<std::string>& levels) {
  Json j = Json::object();
  for (std::size_t i = 0; i < factors.size() && i < levels.size(); ++i)
    j[plan.factors[factors[i]].key] = levels[i];
  return j;
}

bool any_detection(const std::vector<RunRow>& runs) {
  return std::any_of(runs.begin(), runs.end(),
                     [](const RunRow& r) { return r.detection_recall.has_value(); });
}

// One table: a header of its factors and the metrics, then a row per cell.
std::string table_md(const Plan& plan, const SweepTable& table, bool detection) {
  std::string md = "|";
  std::string rule = "|";
  for (std::size_t f : table.factors) {
    md += ' ';
    md += md_escape(plan.factors[f].key);
    md += " |";
    rule += "---|";
  }
  md += " runs | success rate | ft2, m | % in formation after ft2 |";
  rule += "---|---|---|---|";
  if (detection) {
    md += " detection recall | detection precision | bearing error RMS, mrad |";
    rule += "---|---|---|";
  }
  md += "\n" + rule + "\n";
  for (const auto& c : table.cells) {
    md += "|";
    for (const auto& level : c.levels) {
      md += ' ';
      md += md_escape(level);
      md += " |";
    }
    constexpr double kInf = std::numeric_limits<double>::infinity();
    for (const std::string& cell :
         {std::to_string(c.runs), success_text(c), mean_text(c.ft2_m, 2, 0.0, kInf),
          mean_text(c.pct_in_formation_after_ft2, 1, 0.0, 100.0)}) {
      md += ' ';
      md += cell;
      md += " |";
    }
    if (detection) {
      Estimate mrad = c.bearing_error_rad_rms;
      for (auto* v : {&mrad.mean, &mrad.lo, &mrad.hi})
        if (*v) **v *= 1e3;
      for (const std::string& cell :
           {mean_text(c.detection_recall, 3, 0.0, 1.0),
            mean_text(c.detection_precision, 3, 0.0, 1.0), mean_text(mrad, 1, 0.0, kInf)}) {
        md += ' ';
        md += cell;
        md += " |";
      }
    }
    md += "\n";
  }
  return md;
}

}  // namespace

std::string sweep_runs_csv(const Plan& plan, const std::vector<RunRow>& runs) {
  std::size_t phases = 1;
  for (const auto& r : runs) phases = std::max(phases, r.ft2_m.size());
  const bool perception_factor = std::any_of(plan.factors.begin(), plan.factors.end(),
                                             [](const Factor& f) { return f.key == "perception"; });
  std::string out = "world,seed";
  for (const auto& f : plan.factors) {
    out += ',';
    out += csv_cell(f.key);
  }
  if (!perception_factor) out += ",perception";
  out += ",success,failure_reason";
  for (std::size_t k = 0; k < phases; ++k) out += ",ft2_" + std::to_string(k + 1) + "_m";
  out +=
      ",pct_in_formation_after_ft2,detection_precision,detection_recall,bearing_error_rad_rms,"
      "centroid_error_px_rms,sim_s,wall_s\n";
  for (const auto& r : runs) {
    out += csv_cell(r.world);
    out += ',';
    out += std::to_string(r.seed);
    for (std::size_t f = 0; f < plan.factors.size(); ++f) {
      out += ',';
      if (f < r.levels.size()) out += csv_cell(r.levels[f]);
    }
    if (!perception_factor) {
      out += ',';
      out += csv_cell(r.perception);
    }
    out += r.success ? ",true," : ",false,";
    out += csv_cell(r.failure_reason);
    for (std::size_t k = 0; k < phases; ++k) {
      out += ',';
      if (k < r.ft2_m.size()) out += csv_num(r.ft2_m[k]);
    }
    for (const auto& v : {r.pct_in_formation_after_ft2, r.detection_precision, r.detection_recall,
                          r.bearing_error_rad_rms, r.centroid_error_px_rms, r.sim_s, r.wall_s}) {
      out += ',';
      out += csv_num(v);
    }
    out += '\n';
  }
  return out;
}

std::string sweep_report_json(const Plan& plan, const std::vector<RunRow>& runs, const Totals& t) {
  const Times times = times_of(runs);
  Json j;
  Json s;
  s["name"] = plan.name;
  s["spec"] = plan.file.string();
  Json worlds = Json::array();
  for (const auto& w : plan.worlds) worlds.push_back(w.string());
  s["worlds"] = worlds;
  s["seeds"] = plan.seeds;
  s["set"] = plan.sets;
  Json factors = Json::array();
  for (const auto& f : plan.factors) factors.push_back({{"key", f.key}, {"levels", f.levels}});
  s["factors"] = factors;
  s["jobs"] = t.jobs;
  parts::add_run_counts(s, t, times);
  j["sweep"] = s;
  j["statistics"] = kStatistics;
  Json tables = Json::array();
  for (const auto& table : sweep_tables(plan, runs)) {
    Json tj;
    tj["world"] = table.world;
    Json keys = Json::array();
    for (std::size_t f : table.factors) keys.push_back(plan.factors[f].key);
    tj["factors"] = keys;
    Json rows = Json::array();
    for (const auto& c : table.cells) {
      Json row;
      row["levels"] = levels_json(plan, table.factors, c.levels);
      row["runs"] = c.runs;
      row["successes"] = c.successes;
      Json rate;
      rate["p"] = c.runs > 0 ? Json(static_cast<double>(c.successes) / c.runs) : Json(nullptr);
      rate["lo"] = c.success_ci ? Json(c.success_ci->lo) : Json(nullptr);
      rate["hi"] = c.success_ci ? Json(c.success_ci->hi) : Json(nullptr);
      row["success_rate"] = rate;
      row["ft2_m"] = mean_json(c.ft2_m);
      row["pct_in_formation_after_ft2"] = mean_json(c.pct_in_formation_after_ft2);
      row["detection_recall"] = mean_json(c.detection_recall);
      row["detection_precision"] = mean_json(c.detection_precision);
      row["bearing_error_rad_rms"] = mean_json(c.bearing_error_rad_rms);
      rows.push_back(row);
    }
    tj["rows"] = rows;
    tables.push_back(tj);
  }
  j["tables"] = tables;
  std::vector<std::size_t> all;
  for (std::size_t f = 0; f < plan.factors.size(); ++f) all.push_back(f);
  Json failures = Json::array();
  for (const auto& r : runs)
    if (!r.success)
      failures.push_back({{"world", r.world},
                          {"levels", levels_json(plan, all, r.levels)},
                          {"seed", r.seed},
                          {"reason", r.failure_reason}});
  j["failures"] = failures;
  return j.dump(2) + "\n";
}

std::string sweep_report_md(const Plan& plan, const std::vector<RunRow>& runs, const Totals& t) {
  const Times times = times_of(runs);
  const bool detection = any_detection(runs);
  int successes = 0;
  for (const auto& r : runs) successes += r.success ? 1 : 0;

  std::string md = "# formsim sweep: ";
  md += md_escape(plan.name);
  md += "\n\nSpec `";
  md += plan.file.string();
  md += "`: ";
  md += std::to_string(plan.worlds.size());
  md += plan.worlds.size() == 1 ? " world" : " worlds";
  for (const auto& f : plan.factors) {
    md += " × ";
    md += std::to_string(f.levels.size());
    md += " levels of `";
    md += f.key;
    md += "`";
  }
  md += " × " + std::to_string(plan.seeds.size()) + (plan.seeds.size() == 1 ? " seed" : " seeds");
  md += " = " + std::to_string(t.planned) + " runs; " + std::to_string(t.done) + " done";
  md += parts::outcome_md(t, successes);
  md += parts::overrides_md(plan.sets, "No fixed overrides.", "Fixed overrides:", "");
  md += parts::wall_time_md("Sweep", t, times);
  md +=
      ".\n\nEach cell: estimate [95 % interval]. Success rate: successes/runs, Wilson score "
      "interval. ft2 (conductor travel in m until the first formation is established) and % in "
      "formation after ft2: mean over the successful runs, Student-t interval (n − 1 degrees of "
      "freedom), clipped to the metric's range";
  md += detection
            ? "; detection recall and precision (the pixel pipeline's, against the ground "
              "truth) and the RMS bearing error of its detections in mrad: mean over the runs "
              "that report them, Student-t interval"
            : "";
  md += ". — where there is no value; a single value has no interval.\n";

  const bool many_worlds = plan.worlds.size() > 1;
  const std::string h2 = many_worlds ? "### " : "## ";
  std::string current_world;
  for (const auto& table : sweep_tables(plan, runs)) {
    if (many_worlds && table.world != current_world) {
      current_world = table.world;
      md += "\n## World `" + table.world + "`\n";
    }
    md += "\n" + h2;
    if (table.factors.size() == 1) {
      md += "`" + plan.factors[table.factors[0]].key + "`";
      if (plan.factors.size() > 1) md += " (over the other factors)";
    } else {
      md += "All combinations";
    }
    md += "\n\n";
    md += table_md(plan, table, detection);
  }

  std::string failures;
  for (const auto& r : runs)
    if (!r.success)
      failures += "| `" + r.world + "` | " + md_escape(levels_label(plan, r.levels)) + " | " +
                  std::to_string(r.seed) + " | " + md_escape(r.failure_reason) + " |\n";
  if (!failures.empty()) {
    md += "\n## Failed runs\n\n| world | levels | seed | reason |\n|---|---|---|---|\n";
    md += failures;
  }
  return md;
}

}  // namespace formsim::batch
