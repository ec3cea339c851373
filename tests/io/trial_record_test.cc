// The CSV writers: rows of any length come out whole, with no bytes from outside the row.
#include "io/trial_record.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "core/sha256.h"
#include "support/scratch_dir.h"

namespace formsim::io {
namespace {

// The data lines of a CSV text (the header dropped).
std::vector<std::string> data_lines(const std::string& csv) {
  std::vector<std::string> lines;
  std::size_t start = csv.find('\n') + 1;
  while (start < csv.size()) {
    const std::size_t end = csv.find('\n', start);
    lines.push_back(csv.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

long commas(const std::string& s) { return std::count(s.begin(), s.end(), ','); }

FormationRow formation_row(std::string name, double value) {
  return {1.0, 2.0, std::move(name), 4, true, false, value, value, value, value, value, value};
}

TEST(TrialRecordCsv, LongFormationNamesAreWrittenWhole) {
  for (const std::size_t length : {std::size_t{300}, std::size_t{200000}}) {
    const std::string name(length, 'x');
    const std::string csv = formation_csv({formation_row(name, 0.5), formation_row("line", 0.5)});
    ASSERT_EQ(csv.find('\0'), std::string::npos) << length;
    const auto lines = data_lines(csv);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(commas(lines[0]), commas(lines[1]));
    EXPECT_NE(lines[0].find("," + name + ","), std::string::npos);
    EXPECT_EQ(lines[1], "1.000,2.0000,line,4,1,0,0.5000,0.5000,0.5000,0.5000,0.5000,0.5000");
  }
}

TEST(TrialRecordCsv, HugeNumbersKeepEveryColumn) {
  const std::string f = formation_csv({formation_row("line", 1e300)});
  EXPECT_EQ(f.find('\0'), std::string::npos);
  EXPECT_EQ(commas(data_lines(f)[0]), 11);

  TrajectoryRow t{1e300, 3, 1e300, -1e300, 1e300, 1e300, true, 2, true};
  const std::string tc = trajectory_csv({t});
  EXPECT_EQ(tc.find('\0'), std::string::npos);
  const auto tl = data_lines(tc);
  ASSERT_EQ(tl.size(), 1u);
  EXPECT_EQ(commas(tl[0]), 8);
  const std::string tail = ",conductor,2,1";
  ASSERT_GT(tl[0].size(), tail.size());
  EXPECT_EQ(tl[0].substr(tl[0].size() - tail.size()), tail);

  PerceptionRow p{};
  p.t_s = 1e300;
  p.true_range_m = 1e300;
  p.true_bearing_rad = -1e300;
  p.visible_fraction = 1e300;
  p.centroid_error_px = 1e300;
  const std::string pc = perception_csv({p});
  EXPECT_EQ(pc.find('\0'), std::string::npos);
  EXPECT_EQ(commas(data_lines(pc)[0]), 14);
}

// No inf or nan reaches an output: a value that is not finite is an empty cell in the CSV files
// and null in summary.json.
TEST(TrialRecordCsv, NonFiniteValuesAreEmptyCellsAndJsonNull) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double kNan = std::numeric_limits<double>::quiet_NaN();
  auto no_inf_nan = [](const std::string& text) {
    return text.find("inf") == std::string::npos && text.find("nan") == std::string::npos;
  };
  FormationRow f = formation_row("circle", 0.25);
  f.shape_distance_margin_m = -kInf;
  f.shape_angle_margin_rad = kNan;
  const std::string fc = formation_csv({f});
  EXPECT_EQ(data_lines(fc)[0], "1.000,2.0000,circle,4,1,0,0.2500,0.2500,0.2500,,,0.2500");
  EXPECT_TRUE(no_inf_nan(fc)) << fc;

  const std::string tc = trajectory_csv({{0.5, 3, kInf, -kInf, kNan, 0.25, false, 1, true}});
  EXPECT_EQ(data_lines(tc)[0], "0.500,3,,,,0.250000,follower,1,1");

  const std::string lc = links_csv({{0.5, 2, 1, kNan, -kInf}, {0.6, 2, 1, -0.0125, 0.5}});
  EXPECT_EQ(data_lines(lc)[0], "0.500,2,1,,");
  EXPECT_EQ(data_lines(lc)[1], "0.600,2,1,-0.012500,0.500000");
  EXPECT_TRUE(no_inf_nan(lc)) << lc;

  PerceptionRow p{};
  p.t_s = kNan;
  p.visible_fraction = kInf;
  p.true_bearing_rad = kNan;
  p.true_range_m = -kInf;
  p.centroid_error_px = kInf;
  p.bearing_error_rad = kNan;
  const std::string pc = perception_csv({p});
  EXPECT_EQ(data_lines(pc)[0], ",0,0,0,0,0,,,,,,,0,0,0");
  EXPECT_TRUE(no_inf_nan(pc)) << pc;

  TrialSummary s;
  s.sim_seconds = kNan;
  s.wall_seconds = kInf;
  s.longest_out_spell_s = -kInf;
  s.longest_spin = TrialSummary::Spin{kNan, 3, kInf};
  s.ft2_m = {kInf, std::nullopt};
  s.time_to_form_s = kNan;
  s.robot_errors = {{2, 10, kNan, kInf}};
  s.vision_detection.precision = kNan;
  s.world = "bad \xff name";  // never from the loader, which rejects it; must not throw
  const std::string j = summary_json(s);
  EXPECT_TRUE(no_inf_nan(j)) << j;
  EXPECT_NE(j.find("\"sim_seconds\": null"), std::string::npos) << j;
  EXPECT_NE(j.find("\"real_time_factor\": null"), std::string::npos) << j;
  EXPECT_NE(j.find("\"longest_out_spell_s\": null"), std::string::npos) << j;
  EXPECT_NE(j.find("\"duration_s\": null"), std::string::npos) << j;
  EXPECT_NE(j.find("\"t_s\": null"), std::string::npos) << j;  // the spin's start
  EXPECT_NE(j.find("\"rms_distance_error_m\": null"), std::string::npos) << j;
}

TEST(TrialOutputs, TheSummaryCarriesEveryOutputsSha256) {
  const auto dir = testing::scratch("outputs-sha256");
  { std::ofstream(dir / "world.json") << "{\"name\": \"w\"}\n"; }
  TrialRecord r;
  r.formation.push_back(formation_row("line", 0.5));
  r.summary.state_sha256 = std::string(64, 'a');
  write_trial_outputs(dir, r);
  const auto read = [&](const char* name) {
    std::ifstream in(dir / name, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  };
  const std::string summary = read("summary.json");
  EXPECT_NE(summary.find("\"state_sha256\": \"" + std::string(64, 'a') + "\""), std::string::npos);
  std::size_t at = summary.find("\"outputs_sha256\"");
  ASSERT_NE(at, std::string::npos) << summary;
  for (const char* f :
       {"world.json", "trajectory.csv", "formation.csv", "links.csv", "perception.csv"}) {
    const std::string entry = std::string("\"") + f + "\": \"" + sha256_hex(read(f)) + "\"";
    const std::size_t next = summary.find(entry, at);
    EXPECT_NE(next, std::string::npos) << entry << "\n" << summary;  // each, in the order written
    if (next != std::string::npos) at = next;
  }
}

}  // namespace
}  // namespace formsim::io
