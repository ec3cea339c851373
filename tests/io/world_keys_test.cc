#include "io/world_keys.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <string>

namespace formsim::io {
namespace {

// The keys docs/world-format.md documents under the level-2 heading `section` ("## World file",
// "## Robot file"): the first cell of every table row there that is one backticked dotted key.
std::set<std::string> documented_keys(const std::string& section) {
  std::ifstream in(std::string(FORMSIM_SOURCE_DIR) + "/docs/world-format.md");
  EXPECT_TRUE(in.good());
  const std::regex row(R"(^\| `([a-z0-9_.<>\[\]]+)` \|)");  // <id>: a map keyed by robot id
  std::set<std::string> keys;
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("## ", 0) == 0) inside = line == section;
    std::smatch m;
    if (inside && std::regex_search(line, m, row)) keys.insert(m[1]);
  }
  return keys;
}

// "" when `documented` is exactly `accepted`, else what is missing and what is extra.
std::string mismatch(const std::vector<std::string>& accepted_list,
                     const std::set<std::string>& documented) {
  const std::set<std::string> accepted(accepted_list.begin(), accepted_list.end());
  std::string missing, extra;
  for (const auto& k : accepted)
    if (!documented.count(k)) missing += " " + k;
  for (const auto& k : documented)
    if (!accepted.count(k)) extra += " " + k;
  std::string out;
  if (!missing.empty()) out += "accepted by the loader but not documented:" + missing + "\n";
  if (!extra.empty()) out += "documented but rejected by the loader:" + extra + "\n";
  return out;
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
  EXPECT_EQ(mismatch(world_keys(), documented_keys("## World file")), "");
}

TEST(RobotKeys, AreUniqueDottedPaths) {
  const auto keys = robot_keys();
  const std::set<std::string> unique(keys.begin(), keys.end());
  EXPECT_EQ(unique.size(), keys.size());
  EXPECT_TRUE(unique.count("wheels.radius_m"));
  EXPECT_TRUE(unique.count("sonar.ring[].yaw_deg"));
}

TEST(RobotKeys, DocumentedExactly) {
  EXPECT_EQ(mismatch(robot_keys(), documented_keys("## Robot file")), "");
}

}  // namespace
}  // namespace formsim::io
