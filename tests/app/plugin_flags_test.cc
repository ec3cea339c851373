// --controller / --detector values -> world overrides (app/plugin_flags.h), without running.
#include "app/plugin_flags.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace formsim::app {
namespace {

const std::string kLib = TEST_PLUGIN;

std::string error_of(const PluginFlags& f) {
  try {
    plugin_overrides(f);
  } catch (const batch::ArgError& e) {
    return e.what();
  }
  return "";
}

TEST(PluginFlags, OneOverridePerRobotWithTheAbsolutePath) {
  PluginFlags f;
  f.controllers = {"2,3=plugin:" + kLib, "4=python:" + kLib};
  f.detectors = {"2=plugin:" + kLib};
  EXPECT_EQ(plugin_overrides(f),
            (std::vector<std::string>{"controller.robots.2={plugin: \"" + kLib + "\"}",
                                      "controller.robots.3={plugin: \"" + kLib + "\"}",
                                      "controller.robots.4={python: \"" + kLib + "\"}",
                                      "detector.robots.2={plugin: \"" + kLib + "\"}"}));
}

TEST(PluginFlags, RelativePathsAreMadeAbsolute) {
  const std::filesystem::path lib(kLib);
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(lib.parent_path());
  PluginFlags f;
  f.controllers = {"2=plugin:./" + lib.filename().string()};
  const auto sets = plugin_overrides(f);
  std::filesystem::current_path(cwd);
  EXPECT_EQ(sets, (std::vector<std::string>{"controller.robots.2={plugin: \"" + kLib + "\"}"}));
}

TEST(PluginFlags, MalformedValuesSayWhatIsWrong) {
  auto controller = [](const std::string& v) {
    PluginFlags f;
    f.controllers = {v};
    return error_of(f);
  };
  EXPECT_EQ(
      controller("plugin:x.so"),
      "--controller 'plugin:x.so': no '=' (expected IDS=plugin:LIB.so or IDS=python:FILE.py)");
  EXPECT_EQ(controller("0=plugin:" + kLib),
            "--controller '0=plugin:" + kLib +
                "': '0' is not a robot id (a whole number >= 1; several: 2,3)");
  EXPECT_NE(controller("2,,3=plugin:" + kLib).find("'' is not a robot id"), std::string::npos);
  EXPECT_NE(controller("x=plugin:" + kLib).find("'x' is not a robot id"), std::string::npos);
  EXPECT_EQ(controller("2=lib:" + kLib), "--controller '2=lib:" + kLib +
                                             "': unknown kind 'lib' (expected IDS=plugin:LIB.so "
                                             "or IDS=python:FILE.py)");
  EXPECT_EQ(controller("2=plugin:"), "--controller '2=plugin:': no file after 'plugin:'");
  EXPECT_EQ(controller("2=plugin:/nonexistent/libx.so"),
            "--controller '2=plugin:/nonexistent/libx.so': no such file /nonexistent/libx.so");
  EXPECT_EQ(controller("2=plugin:/tmp"),
            "--controller '2=plugin:/tmp': /tmp is not a regular file");
  PluginFlags twice;
  twice.controllers = {"2=plugin:" + kLib, "3,2=plugin:" + kLib};
  EXPECT_EQ(error_of(twice),
            "--controller '3,2=plugin:" + kLib + "': robot 2 is given a controller twice");
  PluginFlags python_detector;
  python_detector.detectors = {"2=python:" + kLib};
  EXPECT_EQ(error_of(python_detector), "--detector '2=python:" + kLib +
                                           "': unknown kind 'python' (expected IDS=plugin:LIB.so)");
}

}  // namespace
}  // namespace formsim::app
