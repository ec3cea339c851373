// `formsim report`'s C++ side alone: where it finds the report script, what exit status it passes
// on, and that a failing report never changes the exit status of the command it follows. The
// "python" here is /bin/sh running small scripts; report_test.sh runs the real one.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/report_command.h"

namespace {

namespace fs = std::filesystem;
using formsim::app::find_report_script;
using formsim::app::make_report;
using formsim::app::report_after;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("formsim_test_report_cmd_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// Sets an environment variable for one test and restores the old value.
class Env {
 public:
  Env(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old, had_ = true;
    setenv(name, value.c_str(), 1);
  }
  ~Env() { had_ ? setenv(name_, old_.c_str(), 1) : unsetenv(name_); }
  Env(const Env&) = delete;
  Env& operator=(const Env&) = delete;

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

TEST(ReportCommand, FindsTheScriptInTheBuildTreeTwoLevelsAboveTheBinary) {
  unsetenv("FORMSIM_REPORT_SCRIPT");
  const fs::path d = scratch("find");
  write(d / "build" / "src" / "app" / "formsim", "");
  std::vector<fs::path> searched;
  EXPECT_FALSE(find_report_script(d / "build" / "src" / "app" / "formsim", &searched));
  ASSERT_FALSE(searched.empty());
  EXPECT_EQ(searched[0], fs::canonical(d) / "build" / "python" / "formsim-report.py");
  write(d / "build" / "python" / "formsim-report.py", "");
  const auto found = find_report_script(d / "build" / "src" / "app" / "formsim", nullptr);
  ASSERT_TRUE(found);
  EXPECT_EQ(*found, fs::canonical(d) / "build" / "python" / "formsim-report.py");
}

TEST(ReportCommand, TheEnvironmentOverridesTheScript) {
  const fs::path d = scratch("env");
  write(d / "mine.py", "");
  {
    Env env("FORMSIM_REPORT_SCRIPT", (d / "mine.py").string());
    const auto found = find_report_script("/nonexistent/formsim", nullptr);
    ASSERT_TRUE(found);
    EXPECT_EQ(*found, d / "mine.py");
  }
  Env env("FORMSIM_REPORT_SCRIPT", (d / "missing.py").string());
  EXPECT_FALSE(find_report_script("/proc/self/exe", nullptr));
}

// The script's exit status comes through as 0 or 2; anything else is 1.
TEST(ReportCommand, PassesOnTheScriptsStatus) {
  const fs::path d = scratch("status");
  Env python("FORMSIM_PYTHON", "/bin/sh");
  for (const auto& [script_rc, expected] : {std::pair{0, 0}, {2, 2}, {5, 1}, {1, 1}}) {
    write(d / "report.sh", "exit " + std::to_string(script_rc) + "\n");
    Env script("FORMSIM_REPORT_SCRIPT", (d / "report.sh").string());
    EXPECT_EQ(make_report(d, true, "test"), expected) << script_rc;
  }
}

TEST(ReportCommand, NoPythonIsAFailure) {
  const fs::path d = scratch("nopython");
  write(d / "report.sh", "exit 0\n");
  Env script("FORMSIM_REPORT_SCRIPT", (d / "report.sh").string());
  Env python("FORMSIM_PYTHON", (d / "no-such-python").string());
  EXPECT_EQ(make_report(d, true, "test"), 1);
}

// The script gets DIR (and --quiet): it writes them where report_after can see them.
TEST(ReportCommand, AFailedReportKeepsTheCommandsStatus) {
  const fs::path d = scratch("after");
  write(d / "report.sh", "echo \"$@\" > \"$1/args\"; exit 3\n");
  Env script("FORMSIM_REPORT_SCRIPT", (d / "report.sh").string());
  Env python("FORMSIM_PYTHON", "/bin/sh");
  EXPECT_EQ(report_after(0, true, d, true, "test"), 0);  // report failed: still 0
  std::ifstream args(d / "args");
  std::string line;
  std::getline(args, line);
  EXPECT_EQ(line, d.string() + " --quiet");
  fs::remove(d / "args");
  EXPECT_EQ(report_after(130, true, d, true, "test"), 130);  // interrupted: no report
  EXPECT_FALSE(fs::exists(d / "args"));
  EXPECT_EQ(report_after(0, false, d, true, "test"), 0);  // --no-report
  EXPECT_FALSE(fs::exists(d / "args"));
}

}  // namespace
