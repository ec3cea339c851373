#pragma once
// The paper's Tables 1-5 (data/paper-tables.json), which a battery's report.md sets its worlds
// beside: which row a world stands for, by name, and where the file is.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace formsim::batch {

// A row of the paper's tables.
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
// The file's tables; throws formsim::Error "FILE: ...".
PaperTables load_paper_tables(const std::filesystem::path& file);

// The paper row a world stands for, by name: t1-line-n4 -> Table 1 line,
// t3-circle-n6-conductor-out -> Table 3 circle, t4-diamond-to-wedge-n4 -> Table 4 diamond -> wedge,
// t5-diamond-obstacles-n4 -> Table 5 diamond, obstacle field, ... nullptr when none.
const PaperRow* paper_row_for(const PaperTables& paper, const std::string& world);

// Whether a world name fits a row's `match` ('*' at the end: any non-empty rest).
bool pattern_matches(const std::string& pattern, const std::string& name);

// "Table 1: Stability, averaged over 10 runs for each formation." ("" outside 1..5).
const char* table_title(int table);
// The N of a table from its key ("table1_stability_n4" -> 4), 0 if none.
int table_n(const std::string& key);

// Where the paper's tables are when no --paper-tables is given: <dir of each world
// file>/../../data/paper-tables.json, then <exe>/../../../data/paper-tables.json (the build
// tree). The candidates, in order, go to `searched` when given.
std::optional<std::filesystem::path> find_paper_tables(
    const std::vector<std::filesystem::path>& world_files, const std::filesystem::path& exe,
    std::vector<std::filesystem::path>* searched = nullptr);

}  // namespace formsim::batch
