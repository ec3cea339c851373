// The CSV writers: rows of any length come out whole, with no bytes from outside the row.
#include "io/trial_record.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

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

}  // namespace
}  // namespace formsim::io
