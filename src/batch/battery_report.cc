// The battery's layout of the reports: per world, and beside the paper's Tables 1-5.
#include <algorithm>
#include <map>
#include <set>

#include "batch/aggregate.h"
#include "batch/report_parts.h"
#include "batch/report_text.h"
#include "batch/reports.h"
#include "io/json_num.h"

namespace formsim::batch {
namespace {

namespace fs = std::filesystem;
using io::json_num;
using parts::Json;

Json stat_json(const Estimate& s) {
  Json j;
  j["n"] = s.n;
  j["mean"] = json_num(s.mean);
  j["std"] = json_num(s.std);
  return j;
}

// "0.83 (0.210)"; "0.83 (—)" for a single value; "—" for none.
std::string stat_text(const Estimate& s, int mean_decimals, int std_decimals) {
  if (!s.mean) return "—";
  std::string t = fixed(*s.mean, mean_decimals);
  t += " (";
  t += s.std ? fixed(*s.std, std_decimals) : std::string("—");
  t += ")";
  return t;
}

std::string paper_text(const std::optional<double>& mean, const std::optional<double>& sd,
                       int mean_decimals, int std_decimals) {
  if (!mean) return "—";
  std::string t = fixed(*mean, mean_decimals);
  if (sd) {
    t += " (";
    t += fixed(*sd, std_decimals);
    t += ")";
  }
  return t;
}

std::string runs_text(const WorldStats& s) {
  return std::to_string(s.successes) + "/" + std::to_string(s.runs);
}

Estimate phase(const WorldStats& s, std::size_t k) {
  return k < s.ft2_m.size() ? s.ft2_m[k] : Estimate{};
}

// The tables of the paper that have worlds, then the worlds of no table.
std::string tables_md(const std::vector<WorldStats>& stats, const PaperTables& paper) {
  std::string md;
  std::set<std::string> in_paper;
  for (int table = 1; table <= 5; ++table) {
    std::vector<std::pair<const PaperRow*, const WorldStats*>> rows;
    for (const auto& r : paper.rows) {
      if (r.table != table) continue;
      for (const auto& s : stats)
        if (!in_paper.count(s.world) && pattern_matches(r.match, s.world) &&
            paper_row_for(paper, s.world) == &r) {
          rows.emplace_back(&r, &s);
          in_paper.insert(s.world);
        }
    }
    if (rows.empty()) continue;
    const int n = table_n(rows.front().first->key);
    md += "\n## ";
    md += table_title(table);
    md += "\n\n";
    if (table <= 2) {
      md += "| N = " + std::to_string(n) + ", " + fixed(paper.course_m, 1) +
            " meters | formsim ft2, m (std) | formsim % in formation after ft2 (std) | formsim "
            "successful runs | paper ft2, m | paper % in formation after ft2 (std) | paper runs "
            "|\n|---|---|---|---|---|---|---|\n";
      for (const auto& [r, s] : rows) {
        md += "| " + r->label + " (`" + s->world + "`) | " + stat_text(phase(*s, 0), 2, 3) + " | " +
              stat_text(s->pct_in_formation_after_ft2, 1, 1) + " | " + runs_text(*s) + " | " +
              paper_text(r->ft2_m, std::nullopt, 1, 3) + " | " +
              paper_text(r->pct, r->pct_std, 1, 1) + " | " + std::to_string(r->runs) + " |\n";
      }
    } else {
      const std::string first = table == 3
                                    ? "robot drop-outs (start: N = " + std::to_string(n) + ")"
                                    : "N = " + std::to_string(n);
      md += "| " + first +
            " | formsim ft2(1), m (std) | formsim ft2(2), m (std) | formsim successful runs | "
            "paper ft2(1) (std) | paper ft2(2) (std) | paper runs |\n"
            "|---|---|---|---|---|---|---|\n";
      for (const auto& [r, s] : rows) {
        md += "| " + r->label + " (`" + s->world + "`) | " + stat_text(phase(*s, 0), 2, 3) + " | " +
              stat_text(phase(*s, 1), 2, 3) + " | " + runs_text(*s) + " | " +
              paper_text(r->ft2_m, r->ft2_std, 1, 3) + " | " +
              paper_text(r->ft2_2_m, r->ft2_2_std, 1, 3) + " | " + std::to_string(r->runs) + " |\n";
      }
    }
  }

  std::vector<const WorldStats*> others;
  int other_phases = 1;
  for (const auto& s : stats)
    if (!in_paper.count(s.world)) {
      others.push_back(&s);
      other_phases = std::max(other_phases, s.phases);
    }
  if (!others.empty()) {
    md += "\n## Other worlds\n\n| world |";
    std::string rule = "|---|";
    for (int k = 0; k < other_phases; ++k) {
      md += other_phases == 1 ? std::string(" ft2, m (std) |")
                              : " ft2(" + std::to_string(k + 1) + "), m (std) |";
      rule += "---|";
    }
    md += " % in formation after ft2 (std) | successful runs |\n";
    rule += "---|---|\n";
    md += rule;
    for (const WorldStats* s : others) {
      md += "| `" + s->world + "` |";
      for (int k = 0; k < other_phases; ++k) {
        md += ' ';
        md += stat_text(phase(*s, static_cast<std::size_t>(k)), 2, 3);
        md += " |";
      }
      md += ' ';
      md += stat_text(s->pct_in_formation_after_ft2, 1, 1);
      md += " | ";
      md += runs_text(*s);
      md += " |\n";
    }
  }
  return md;
}

}  // namespace

std::string battery_runs_csv(const std::vector<RunRow>& runs) {
  std::size_t phases = 2;
  for (const auto& r : runs) phases = std::max(phases, r.ft2_m.size());
  std::string out =
      "world,seed,perception,ft2_1_m,ft2_2_m,pct_in_formation_after_ft2,success,failure_reason,"
      "sim_s,wall_s";
  for (std::size_t k = 2; k < phases; ++k) out += ",ft2_" + std::to_string(k + 1) + "_m";
  out += '\n';
  auto ft2 = [](const RunRow& r, std::size_t k) {
    return k < r.ft2_m.size() ? csv_num(r.ft2_m[k]) : std::string();
  };
  for (const auto& r : runs) {
    out += csv_cell(r.world);
    out += ',';
    out += std::to_string(r.seed);
    out += ',';
    out += csv_cell(r.perception);
    out += ',';
    out += ft2(r, 0);
    out += ',';
    out += ft2(r, 1);
    out += ',';
    out += csv_num(r.pct_in_formation_after_ft2);
    out += ',';
    out += r.success ? "true" : "false";
    out += ',';
    out += csv_cell(r.failure_reason);
    out += ',';
    out += csv_num(r.sim_s);
    out += ',';
    out += csv_num(r.wall_s);
    for (std::size_t k = 2; k < phases; ++k) {
      out += ',';
      out += ft2(r, k);
    }
    out += '\n';
  }
  return out;
}

std::string battery_report_json(const Plan& plan, const std::vector<RunRow>& runs,
                                const PaperTables& paper, const Totals& t) {
  const auto stats = aggregate(runs);
  const Times times = times_of(stats);
  Json j;
  Json b;
  b["seeds"] = static_cast<int>(plan.seeds.size());
  b["jobs"] = t.jobs;
  b["sets"] = plan.sets;
  b["robot_models"] = parts::robots_json(runs);
  b["worlds"] = static_cast<int>(plan.worlds.size());
  parts::add_run_counts(b, t, times);
  j["battery"] = b;
  j["statistics"] =
      "mean and sample standard deviation (n-1) over the successful runs (every formation phase "
      "formed, no error), for the phases that formed; std null for fewer than 2 values";
  std::map<std::string, fs::path> file_of;
  for (const auto& f : plan.worlds) file_of.emplace(world_stem(f), f);
  Json worlds = Json::array();
  for (const auto& s : stats) {
    Json w;
    w["world"] = s.world;
    if (auto it = file_of.find(s.world); it != file_of.end())
      w["file"] = it->second.string();
    else
      w["file"] = nullptr;
    if (const PaperRow* row = paper_row_for(paper, s.world))
      w["paper"] = {{"table", row->table},
                    {"key", row->key},
                    {"row", row->label},
                    {"ft2_m", json_num(row->ft2_m)},
                    {"ft2_std", json_num(row->ft2_std)},
                    {"ft2_2_m", json_num(row->ft2_2_m)},
                    {"ft2_2_std", json_num(row->ft2_2_std)},
                    {"pct", json_num(row->pct)},
                    {"pct_std", json_num(row->pct_std)},
                    {"runs", row->runs}};
    else
      w["paper"] = nullptr;
    w["runs"] = s.runs;
    w["successes"] = s.successes;
    Json ft2 = Json::array();
    for (const auto& f : s.ft2_m) ft2.push_back(stat_json(f));
    w["ft2_m"] = ft2;
    w["pct_in_formation_after_ft2"] = stat_json(s.pct_in_formation_after_ft2);
    w["sim_seconds"] = s.times.sim_s;
    w["wall_seconds"] = s.times.wall_s;
    w["real_time_factor"] =
        s.times.wall_s > 0 ? Json(s.times.sim_s / s.times.wall_s) : Json(nullptr);
    Json failures = Json::array();
    for (const auto& r : runs)
      if (r.world == s.world && !r.success)
        failures.push_back({{"seed", r.seed}, {"reason", r.failure_reason}});
    w["failures"] = failures;
    worlds.push_back(w);
  }
  j["worlds"] = worlds;
  return j.dump(2) + "\n";
}

std::string battery_report_md(const Plan& plan, const std::vector<RunRow>& runs,
                              const PaperTables& paper, const Totals& t) {
  const auto stats = aggregate(runs);
  const Times times = times_of(stats);
  int successes = 0;
  for (const auto& s : stats) successes += s.successes;
  const int seeds = static_cast<int>(plan.seeds.size());

  std::string md = "# formsim battery\n\n";
  md += std::to_string(stats.size());
  md += stats.size() == 1 ? " world × " : " worlds × ";
  md += seeds == 1 ? std::string("1 seed (seed 1)")
                   : std::to_string(seeds) + " seeds (1–" + std::to_string(seeds) + ")";
  md += ": " + std::to_string(t.done) + " of " + std::to_string(t.planned) + " runs done";
  md += parts::outcome_md(t, successes);
  md += parts::overrides_md(plan.sets, "No overrides.", "Overrides:", "--set ");
  md += parts::robots_md(runs);
  md += parts::wall_time_md("Battery", t, times);
  md +=
      ".\n\nformsim: mean (std) of its runs; paper: Fredslund & Matarić, Stage. ft2 is the "
      "distance travelled by the conductor, in metres, until the formation is first "
      "established (ft2(2): the adapted formation after the event at " +
      fixed(paper.event_at_m, 1) + " m).\n";
  md += tables_md(stats, paper);
  md +=
      "\nformsim's means and standard deviations (sample, n − 1) are over its successful runs "
      "(every formation phase formed, no error), for the phases that formed; — where there is no "
      "such run (or, for a std, fewer than two). The paper's runs column is the number of runs its "
      "averages are over; its Tables 1–2 give no std for ft2.\n";

  std::string failures;
  for (const auto& r : runs)
    if (!r.success)
      failures += "| `" + r.world + "` | " + std::to_string(r.seed) + " | " +
                  md_escape(r.failure_reason) + " |\n";
  if (!failures.empty()) {
    md += "\n## Failed runs\n\n| world | seed | reason |\n|---|---|---|\n";
    md += failures;
  }
  return md;
}

}  // namespace formsim::batch
