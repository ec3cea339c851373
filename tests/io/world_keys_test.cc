#include "io/world_keys.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <string>

namespace formsim::io {
namespace {

// The keys docs/world-format.md documents for world files: the first cell of every table row
// between "## World file" and "## Robot file", when it is one backticked dotted key.
std::set<std::string> documented_world_keys() {
  std::ifstream in(std::string(FORMSIM_SOURCE_DIR) + "/docs/world-format.md");
  EXPECT_TRUE(in.good());
  const std::regex row(R"(^\| `([a-z0-9_.\[\]]+)` \|)");
  std::set<std::string> keys;
  bool in_world = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("## ", 0) == 0) in_world = line == "## World file";
    std::smatch m;
    if (in_world && std::regex_search(line, m, row)) keys.insert(m[1]);
  }
  return keys;
}

TEST(WorldKeys, AreUniqueDottedPaths) {
  const auto keys = world_keys();
  const std::set<std::string> unique(keys.begin(), keys.end());
  EXPECT_EQ(unique.size(), keys.size());
  EXPECT_TRUE(unique.count("camera.ptz.mode"));
  EXPECT_TRUE(unique.count("controller.k_bearing"));
  EXPECT_TRUE(unique.count("obstacles[].box.pose.yaw_deg"));
}

TEST(WorldKeys, DocumentedExactly) {
  const auto loader = world_keys();
  const std::set<std::string> accepted(loader.begin(), loader.end());
  const std::set<std::string> documented = documented_world_keys();
  std::string missing, extra;
  for (const auto& k : accepted)
    if (!documented.count(k)) missing += " " + k;
  for (const auto& k : documented)
    if (!accepted.count(k)) extra += " " + k;
  EXPECT_EQ(missing, "") << "keys the loader accepts but docs/world-format.md lacks";
  EXPECT_EQ(extra, "") << "keys docs/world-format.md lists but the loader rejects";
}

}  // namespace
}  // namespace formsim::io
