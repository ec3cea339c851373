#include "batch/paper_tables.h"

#include <algorithm>
#include <charconv>
#include <utility>

#include "batch/json_read.h"
#include "batch/report_text.h"
#include "core/diagnostics.h"

namespace formsim::batch {
namespace {

namespace fs = std::filesystem;
using json::Json;
using json::opt_number;
using json::opt_string;

// Short obstacle name of a Table 5 row, as in the world names: wall1, wall2, obstacles.
std::string obstacle_short(const std::string& obstacle) {
  if (obstacle.rfind("wall1", 0) == 0) return "wall1";
  if (obstacle.rfind("wall2", 0) == 0) return "wall2";
  if (obstacle.find("field") != std::string::npos || obstacle.find("obstacle") != std::string::npos)
    return "obstacles";
  std::string s = obstacle.substr(0, obstacle.find(' '));
  return s;
}

}  // namespace

const char* table_title(int table) {
  switch (table) {
    case 1:
      return "Table 1: Stability, averaged over 10 runs for each formation.";
    case 2:
      return "Table 2: Stability, averaged over 10 (9) runs for each.";
    case 3:
      return "Table 3: Robustness, averaged over 10 runs for each.";
    case 4:
      return "Table 4: Switching, averaged over 10 (9) runs for each.";
    case 5:
      return "Table 5: Simulation, obstacle avoidance; average over 10 (9) runs.";
    default:
      return "";
  }
}

int table_n(const std::string& key) {
  const auto pos = key.rfind("_n");
  if (pos == std::string::npos) return 0;
  int n = 0;
  const char* b = key.data() + pos + 2;
  const char* e = key.data() + key.size();
  const auto r = std::from_chars(b, e, n);
  return r.ec == std::errc() && r.ptr == e ? n : 0;
}

bool pattern_matches(const std::string& pattern, const std::string& name) {
  if (!pattern.empty() && pattern.back() == '*') {
    const std::string prefix = pattern.substr(0, pattern.size() - 1);
    return name.size() > prefix.size() && name.compare(0, prefix.size(), prefix) == 0;
  }
  return pattern == name;
}

PaperTables parse_paper_tables(std::string_view json_text) {
  const Json j = json::parse_object(json_text);
  PaperTables p;
  try {
    p.source = opt_string(j, "source");
    if (auto c = j.find("criteria"); c != j.end() && c->is_object()) {
      if (auto course = opt_number(*c, "course_m")) p.course_m = *course;
      if (auto event = opt_number(*c, "event_at_m")) p.event_at_m = *event;
    }
    std::vector<std::pair<int, std::string>> keys;
    for (const auto& [key, value] : j.items()) {
      if (key.size() > 6 && key.rfind("table", 0) == 0 && key[5] >= '1' && key[5] <= '5' &&
          key[6] == '_' && value.is_array())
        keys.emplace_back(key[5] - '0', key);
    }
    std::sort(keys.begin(), keys.end());
    for (const auto& [table, key] : keys) {
      const int key_n = table_n(key);
      for (const auto& row : j[key]) {
        if (!row.is_object()) throw Error(key + " holds a non-object");
        PaperRow r;
        r.table = table;
        r.key = key;
        const int n = row.contains("n") ? row["n"].get<int>() : key_n;
        std::string nt = "-n";
        nt += std::to_string(n);
        const std::string formation = opt_string(row, "formation");
        std::string prefix = "t";
        prefix += std::to_string(table);
        prefix += '-';
        if (table == 4) {
          const std::string from = opt_string(row, "from"), to = opt_string(row, "to");
          r.label = from + " → " + to;
          r.match = prefix + from + "-to-" + to + nt;
        } else if (table == 3) {
          r.label = formation;
          if (auto drop = opt_number(row, "drop")) {
            r.label += ", ";
            r.label += std::to_string(static_cast<int>(*drop));
            r.label += " out";
          }
          r.match = prefix + formation + nt + "-*";
        } else if (table == 5) {
          const std::string obstacle = obstacle_short(opt_string(row, "obstacle"));
          r.label = formation + ", " + obstacle;
          r.match = prefix + formation + "-" + obstacle + nt;
        } else {
          r.label = formation;
          r.match = prefix + formation + nt;
        }
        if (table <= 2) {
          r.ft2_m = opt_number(row, "ft2_m");
          r.pct = opt_number(row, "pct_in_formation");
          r.pct_std = opt_number(row, "pct_std");
        } else {
          r.ft2_m = opt_number(row, "ft2_1_m");
          r.ft2_std = opt_number(row, "ft2_1_std");
          r.ft2_2_m = opt_number(row, "ft2_2_m");
          r.ft2_2_std = opt_number(row, "ft2_2_std");
        }
        r.runs = row.contains("runs") ? row["runs"].get<int>() : 0;
        p.rows.push_back(std::move(r));
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(e.what());
  }
  if (p.rows.empty()) throw Error("no table1_..table5_ rows");
  return p;
}

const PaperRow* paper_row_for(const PaperTables& paper, const std::string& world) {
  for (const auto& r : paper.rows)
    if (pattern_matches(r.match, world)) return &r;
  return nullptr;
}

std::optional<fs::path> find_paper_tables(const std::vector<fs::path>& world_files,
                                          const fs::path& exe, std::vector<fs::path>* searched) {
  std::vector<fs::path> candidates;
  auto add = [&](const fs::path& p) {
    const fs::path c = p.lexically_normal();
    if (std::find(candidates.begin(), candidates.end(), c) == candidates.end())
      candidates.push_back(c);
  };
  for (const auto& w : world_files) {
    std::error_code ec;
    fs::path dir = fs::absolute(w, ec).parent_path();
    add(dir / ".." / ".." / "data" / "paper-tables.json");
  }
  if (!exe.empty()) {
    std::error_code ec;
    fs::path e = fs::canonical(exe, ec);
    if (ec) e = fs::absolute(exe, ec);
    add(e.parent_path() / ".." / ".." / ".." / "data" / "paper-tables.json");
  }
  if (searched) *searched = candidates;
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c;
  }
  return std::nullopt;
}

PaperTables load_paper_tables(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw Error(file.string() + ": cannot read it");
  try {
    return parse_paper_tables(read_text(file));
  } catch (const std::exception& e) {
    throw Error(file.string() + ": " + e.what());
  }
}

}  // namespace formsim::batch
