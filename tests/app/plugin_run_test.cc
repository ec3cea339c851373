// `formsim run|battery --controller ...` with real plugins (tests/plugin/data), run as a user
// would: bad plugins are bad input before the trial, a plugin's error fails the trial with its
// message, and a plugin that crashes still leaves a failed summary.json (and a battery goes on).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "shell.h"

namespace {

namespace fs = std::filesystem;
using formsim::testing::scratch;
using formsim::testing::sh;
using formsim::testing::ShellResult;
using formsim::testing::slurp;

const std::string kBin = FORMSIM_BINARY;
const std::string kSrc = FORMSIM_SOURCE_DIR;
const std::string kPlugin = TEST_PLUGIN;
const std::string kFollow = kSrc + "/worlds/follow-n2.yaml";
const std::string kShort = " --set duration.conductor_travel_m=1 --set duration.max_sim_s=3";

nlohmann::json summary(const fs::path& out) {
  return nlohmann::json::parse(slurp(out / "summary.json"));
}

TEST(PluginRun, HelpDocumentsTheFlags) {
  for (const char* cmd : {" run --help", " battery --help", " sweep --help"}) {
    const ShellResult r = sh(kBin + cmd);
    EXPECT_EQ(r.status, 0);
    EXPECT_NE(r.output.find("--controller"), std::string::npos) << cmd;
    EXPECT_NE(r.output.find("--detector"), std::string::npos) << cmd;
  }
}

TEST(PluginRun, MalformedFlagIsBadInput) {
  const fs::path d = scratch("plugin_flag");
  const ShellResult r =
      sh(kBin + " run " + kFollow + " --out " + (d / "out").string() + " --controller 2:x.so");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("formsim: error: --controller '2:x.so': no '='"), std::string::npos)
      << r.output;
  const ShellResult b = sh(kBin + " battery " + kFollow + " --out " + (d / "bat").string() +
                           " --detector 2=python:" + kPlugin);
  EXPECT_EQ(b.status, 2) << b.output;
  EXPECT_NE(b.output.find("formsim battery: error: --detector"), std::string::npos) << b.output;
}

TEST(PluginRun, UnusablePluginIsBadInputBeforeTheTrial) {
  const fs::path d = scratch("plugin_unusable");
  const ShellResult r = sh(kBin + " run " + kFollow + " --out " + (d / "out").string() +
                           " --controller 2=plugin:" + TEST_PLUGIN_MISSING_STEP +
                           " --detector 1=plugin:" + TEST_PLUGIN_ABI_MISMATCH);
  EXPECT_EQ(r.status, 2) << r.output;
  // Both found in one pass, each named by the override that brought it.
  EXPECT_NE(r.output.find("--set controller.robots.2={plugin: \"" +
                          std::string(TEST_PLUGIN_MISSING_STEP) + "\"}: error: plugin " +
                          TEST_PLUGIN_MISSING_STEP + " does not export formsim_controller_step()"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("was built for plugin ABI version 42"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out" / "summary.json"));
}

TEST(PluginRun, WorldFileErrorsAreLocated) {
  const fs::path d = scratch("plugin_world");
  std::string world = slurp(kFollow);
  world.replace(world.find("../models"), 9, kSrc + "/models");
  world +=
      "controller:\n  robots:\n    2: {plugin: libnone.so}\n    5: {plugin: " + kPlugin + "}\n";
  std::ofstream(d / "w.yaml") << world;
  const ShellResult r =
      sh(kBin + " run " + (d / "w.yaml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  const std::string w = (d / "w.yaml").string();
  EXPECT_NE(r.output.find(w + ":19:17: error: plugin file 'libnone.so' not found"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(w + ":20:5: error: no robot 5 in this world"), std::string::npos)
      << r.output;
}

TEST(PluginRun, PluginErrorFailsTheTrialWithItsMessage) {
  const fs::path d = scratch("plugin_error");
  const ShellResult r = sh(kBin + " run " + kFollow + " -q --out " + (d / "out").string() +
                           " --controller 2=plugin:" + kPlugin +
                           " --set controller.robots.2.params.fail_step=out_of_ideas" + kShort);
  EXPECT_EQ(r.status, 0) << r.output;
  const auto s = summary(d / "out");
  EXPECT_FALSE(s["success"].get<bool>());
  const std::string reason = s["failure_reason"];
  EXPECT_NE(reason.find("controller plugin " + kPlugin + " (robot 2): out_of_ideas"),
            std::string::npos)
      << reason;
}

TEST(PluginRun, CrashLeavesAFailedSummaryNamingThePlugin) {
  const fs::path d = scratch("plugin_crash");
  const ShellResult r = sh(kBin + " run " + kFollow + " -q --out " + (d / "out").string() +
                           " --controller 2=plugin:" + kPlugin +
                           " --set controller.robots.2.params.crash=1" + kShort);
  EXPECT_EQ(r.status, 1) << r.output;
  const std::string reason = summary(d / "out")["failure_reason"];
  EXPECT_EQ(reason, "controller plugin " + kPlugin + " (robot 2) crashed: signal 11 (SIGSEGV)");
  EXPECT_NE(r.output.find("formsim: error: " + reason), std::string::npos) << r.output;
}

TEST(PluginRun, BatteryRecordsACrashingPluginAsFailedAndGoesOn) {
  const fs::path d = scratch("plugin_battery");
  const ShellResult r = sh(kBin + " battery " + kFollow + " --seeds 2 -j 1 -q --no-report --out " +
                           (d / "out").string() + " --controller 2=plugin:" + kPlugin +
                           " --set controller.robots.2.params.crash=1" + kShort);
  ASSERT_TRUE(fs::exists(d / "out" / "runs.csv")) << r.output;
  const std::string csv = slurp(d / "out" / "runs.csv");
  for (const char* row : {"follow-n2,1,", "follow-n2,2,"}) {
    const std::size_t at = csv.find(row);
    ASSERT_NE(at, std::string::npos) << csv;
    const std::string line = csv.substr(at, csv.find('\n', at) - at);
    EXPECT_NE(line.find(",false,"), std::string::npos) << line;
    EXPECT_NE(line.find("crashed: signal 11 (SIGSEGV)"), std::string::npos) << line;
  }
}

// A run with plugins is its worker's last: the next run gets a new process, so that no plugin's
// code or state carries over (the plugin refuses a second trial in one process).
TEST(PluginRun, ARunWithPluginsEndsItsWorker) {
  const fs::path d = scratch("plugin_alone");
  fs::create_directories(d / "pids");
  const ShellResult r =
      sh(kBin + " battery " + kFollow + " --seeds 3 -j 1 -q --no-report --out " +
         (d / "out").string() + " --controller 2=plugin:" + kPlugin +
         " --set controller.robots.2.params.alone=" + (d / "pids").string() + kShort);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string csv = slurp(d / "out" / "runs.csv");
  EXPECT_EQ(csv.find("process "), std::string::npos) << csv;
  int processes = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d / "pids")) ++processes;
  EXPECT_EQ(processes, 3) << csv;
}

}  // namespace
