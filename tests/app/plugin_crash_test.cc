// The crash handler of runs with plugins (app/plugin_crash.h): a real fatal signal in a child
// process, inside a marked plugin call, must leave a failed summary.json that a battery reads.
#include "app/plugin_crash.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <sstream>

#include "batch/summary_reader.h"
#include "plugin/active_call.h"
#include "support/scratch_dir.h"

namespace formsim::app {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Forks a child that installs the handler, enters a plugin call labelled `label` (none when
// null) and raises `sig`; returns its wait status.
// With `written`, the run's own summary was written first (keep_written_summary).
int crash_child(const std::filesystem::path& dir, const char* label, int sig,
                bool written = false) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    install_plugin_crash_handler(dir, "follow-\"n2\"", 7);
    if (written) keep_written_summary();
    if (label) {
      const plugin::ActiveCall call(label);
      ::raise(sig);
    } else {
      ::raise(sig);
    }
    ::_exit(0);  // not reached
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

TEST(PluginCrash, SummaryTemplateParsesAsAFailedRun) {
  const batch::RunRow r =
      batch::parse_summary(crash_summary_json("w", 3, "it \"crashed\""), "w", 3);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure_reason, "it \"crashed\"");
}

TEST(PluginCrash, SegfaultInAPluginLeavesAFailedSummaryNamingIt) {
  const auto dir = testing::scratch("plugin_crash_segv");
  const int status = crash_child(dir, "controller plugin /p/lib\"x\".so (robot 2)", SIGSEGV);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string json = slurp(dir / "summary.json");
  const batch::RunRow r = batch::parse_summary(json, "w", 7);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure_reason,
            "controller plugin /p/lib\"x\".so (robot 2) crashed: signal 11 (SIGSEGV)");
  EXPECT_NE(json.find("\"world\": \"follow-\\\"n2\\\"\""), std::string::npos) << json;
  // Renamed into place: no temporary left behind.
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename(), "summary.json");
}

TEST(PluginCrash, AbortOutsideAPluginCallSaysSo) {
  const auto dir = testing::scratch("plugin_crash_abrt");
  const int status = crash_child(dir, nullptr, SIGABRT);
  ASSERT_TRUE(WIFEXITED(status));
  const batch::RunRow r = batch::parse_summary(slurp(dir / "summary.json"), "w", 7);
  EXPECT_EQ(r.failure_reason,
            "formsim (outside any plugin call; plugins were loaded) crashed: signal 6 (SIGABRT)");
}

// A crash after the run wrote its summary (an exit handler, a sanitizer's exit-time check) must
// not replace it with a crash report.
TEST(PluginCrash, ACrashAfterTheSummaryIsWrittenLeavesIt) {
  const auto dir = testing::scratch("plugin_crash_after");
  { std::ofstream(dir / "summary.json") << "{\"the\": \"run's own\"}\n"; }
  const int status = crash_child(dir, nullptr, SIGABRT, true);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_EQ(slurp(dir / "summary.json"), "{\"the\": \"run's own\"}\n");
}

}  // namespace
}  // namespace formsim::app
