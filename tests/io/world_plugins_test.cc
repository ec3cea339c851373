// controller.robots / detector.robots: robots driven by a user's plugin (model::PluginRef). Only
// the files are checked here; tests/plugin loads real ones.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/world_loader.h"
#include "io/world_test_data.h"

namespace formsim::io {
namespace {

model::World load_ok(const std::string& rel, const std::vector<std::string>& overrides = {}) {
  Diagnostics diags;
  auto w = load_world(data(rel), overrides, diags);
  EXPECT_TRUE(w.has_value()) << diags.format_all();
  return w.value_or(model::World{});
}

TEST(WorldPlugins, NoneByDefault) {
  const auto w = load_ok("worlds/minimal.yaml");
  EXPECT_TRUE(w.controller_plugins.empty());
  EXPECT_TRUE(w.detector_plugins.empty());
}

TEST(WorldPlugins, ReadWithAbsolutePathsAndParamsInFileOrder) {
  const auto w = load_ok("worlds/plugins.yaml");
  ASSERT_EQ(w.controller_plugins.size(), 3u);
  const model::PluginRef& c2 = w.controller_plugins.at(2);
  EXPECT_EQ(c2.kind, model::PluginRef::Kind::shared_library);
  EXPECT_EQ(c2.path, data("plugins/libdummy.so"));
  EXPECT_EQ(c2.params, (std::vector<std::pair<std::string, std::string>>{
                           {"gain", "1.5"}, {"name", "left"}, {"on", "true"}, {"empty", ""}}));
  EXPECT_EQ(c2.where.file, data("worlds/plugins.yaml"));
  EXPECT_EQ(c2.where.line, 10);
  EXPECT_EQ(c2.where.col, 17);
  const model::PluginRef& c3 = w.controller_plugins.at(3);
  EXPECT_EQ(c3.kind, model::PluginRef::Kind::python);
  EXPECT_EQ(c3.path, data("plugins/follow.py"));
  EXPECT_TRUE(c3.params.empty());
  EXPECT_TRUE(w.controller_plugins.count(7));  // a robot an event adds
  ASSERT_EQ(w.detector_plugins.size(), 1u);
  EXPECT_EQ(w.detector_plugins.at(2).path, data("plugins/libdummy.so"));
  // The sections' other keys are still read.
  EXPECT_DOUBLE_EQ(w.detector.hue_tolerance_deg, 10.0);
}

TEST(WorldPlugins, EveryErrorLocatedInOnePass) {
  // "F" stands for the file, "D" for the data folder.
  std::string expected =
      "F:8:8: error: 'controller.robots.1' takes either 'plugin' or 'python', not both\n"
      "F:9:17: error: plugin file 'nothing.so' not found (resolved to 'D/worlds/bad/nothing.so')\n"
      "F:10:61: error: 'controller.robots.3.params.nested' must be a scalar (a plugin parameter "
      "is a string), got a map\n"
      "F:10:75: error: 'controller.robots.3.params.list' must be a scalar (a plugin parameter is "
      "a string), got a list\n"
      "F:11:5: error: no robot 9 in this world for 'controller.robots' (robot ids: 1, 2, 3)\n"
      "F:12:5: error: expected a robot id in 'controller.robots', got 'x'\n"
      "F:13:5: error: no robot 4 in this world for 'controller.robots' (robot ids: 1, 2, 3)\n"
      "F:13:8: error: 'controller.robots.4' needs 'plugin' (a shared library) or 'python' (a "
      "Python file)\n"
      "F:16:8: error: 'detector.robots.1' needs 'plugin' (a shared library)\n"
      "F:16:9: error: unknown key 'python' in 'detector.robots.1' (expected one of: plugin, "
      "params)\n"
      "F:17:17: error: plugin file '../../plugins' is not a regular file (resolved to "
      "'D/plugins')\n"
      "F:17:32: error: unknown key 'gain' in 'detector.robots.2' (expected one of: plugin, "
      "params)\n";
  for (std::size_t at; (at = expected.find("F:")) != std::string::npos;)
    expected.replace(at, 1, data("worlds/bad/plugins.yaml"));
  for (std::size_t at; (at = expected.find("'D/")) != std::string::npos;)
    expected.replace(at + 1, 1, data("").substr(0, data("").size() - 1));
  EXPECT_EQ(errors_of("worlds/bad/plugins.yaml"), expected);
}

// --set reaches a robot's plugin although 2 is numeric (a map keyed by ids, not a list).
TEST(WorldPlugins, OverrideCreatesTheRobotsMap) {
  const std::string lib = data("plugins/libdummy.so");
  const auto w = load_ok("worlds/minimal.yaml", {"controller.robots.2.plugin=" + lib,
                                                 "controller.robots.2.params.friend=1",
                                                 "detector.robots.3.plugin=" + lib});
  ASSERT_EQ(w.controller_plugins.count(2), 1u);
  EXPECT_EQ(w.controller_plugins.at(2).path, lib);
  EXPECT_EQ(w.controller_plugins.at(2).params,
            (std::vector<std::pair<std::string, std::string>>{{"friend", "1"}}));
  EXPECT_EQ(w.controller_plugins.at(2).where.file, "--set controller.robots.2.plugin=" + lib);
  EXPECT_EQ(w.detector_plugins.at(3).path, lib);
}

TEST(WorldPlugins, OverrideOfARobotInTheFile) {
  const auto w = load_ok("worlds/plugins.yaml", {"controller.robots.2.params.gain=3"});
  EXPECT_EQ(w.controller_plugins.at(2).params.front(),
            (std::pair<std::string, std::string>{"gain", "3"}));
}

TEST(WorldPlugins, OverrideErrorsNameTheOverride) {
  EXPECT_EQ(errors_of("worlds/minimal.yaml", {"controller.robots.5.plugin=/nonexistent/lib.so"}),
            "--set controller.robots.5.plugin=/nonexistent/lib.so: error: no robot 5 in this world "
            "for 'controller.robots' (robot ids: 1, 2, 3, 4)\n"
            "--set controller.robots.5.plugin=/nonexistent/lib.so: error: plugin file "
            "'/nonexistent/lib.so' not found (resolved to '/nonexistent/lib.so')\n");
  EXPECT_EQ(errors_of("worlds/minimal.yaml", {"controller.robots.2.pluginn=x"}),
            "--set controller.robots.2.pluginn=x: error: unknown key 'pluginn' in "
            "'controller.robots.2' (expected one of: plugin, python, params)\n"
            "--set controller.robots.2.pluginn=x: error: 'controller.robots.2' needs 'plugin' (a "
            "shared library) or 'python' (a Python file)\n");
}

TEST(WorldPlugins, RobotsMustBeAMap) {
  EXPECT_EQ(errors_of("worlds/minimal.yaml", {"controller.robots=[1]"}),
            "--set controller.robots=[1]: error: expected a map of robot ids for "
            "'controller.robots', got a list\n");
}

}  // namespace
}  // namespace formsim::io
