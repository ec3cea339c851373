// Every world the repository ships (worlds/, all folders) loads without an error, and the scale
// worlds set up their 32- and 100-robot columns, the latter with a marker of its own per robot.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <utility>
#include <vector>

#include "io/world_loader.h"
#include "model/marker_color.h"

namespace formsim::io {
namespace {

namespace fs = std::filesystem;

const fs::path kWorlds = fs::path(FORMSIM_SOURCE_DIR) / "worlds";

TEST(ShippedWorlds, EveryWorldLoadsCleanly) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(kWorlds))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  EXPECT_GE(files.size(), 22u);  // 18 paper worlds, 2 demos, the scale worlds
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    Diagnostics diags;
    const auto w = load_world(file, {}, diags);
    ASSERT_TRUE(w.has_value()) << diags.format_all();
    EXPECT_TRUE(diags.ok()) << diags.format_all();
    EXPECT_EQ(w->name, file.stem().string());
  }
}

TEST(ShippedWorlds, TheScaleWorldIsAThirtyTwoRobotColumn) {
  Diagnostics diags;
  const auto w = load_world(kWorlds / "scale" / "column-n32.yaml", {}, diags);
  ASSERT_TRUE(w.has_value()) << diags.format_all();
  ASSERT_EQ(w->robots.size(), 32u);
  for (std::size_t i = 0; i < w->robots.size(); ++i)
    EXPECT_EQ(w->robots[i].id, static_cast<int>(i) + 1);
  EXPECT_EQ(w->formation.initial, "column");
}

TEST(ShippedWorlds, TheHundredRobotColumnHasAMarkerPerRobot) {
  Diagnostics diags;
  const auto w = load_world(kWorlds / "scale" / "column-n100.yaml", {}, diags);
  ASSERT_TRUE(w.has_value()) << diags.format_all();
  ASSERT_EQ(w->robots.size(), 100u);
  EXPECT_EQ(w->appearance.marker.bands, 2);
  std::set<std::pair<double, double>> codes;
  for (const auto& r : w->robots) {
    const ColorTarget t = model::marker_target(w->appearance.marker, r.id);
    codes.insert({t.hue_deg, t.lower_hue_deg.value_or(-1.0)});
  }
  EXPECT_EQ(codes.size(), 100u);
}

}  // namespace
}  // namespace formsim::io
