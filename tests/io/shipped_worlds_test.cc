// Every world the repository ships (worlds/, all folders) loads without an error,
// and the scale world sets up its 32-robot column.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <vector>

#include "io/world_loader.h"

namespace formsim::io {
namespace {

namespace fs = std::filesystem;

const fs::path kWorlds = fs::path(FORMSIM_SOURCE_DIR) / "worlds";

TEST(ShippedWorlds, EveryWorldLoadsCleanly) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(kWorlds))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  EXPECT_GE(files.size(), 21u);  // 18 paper worlds, 2 demos, the scale world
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

}  // namespace
}  // namespace formsim::io
