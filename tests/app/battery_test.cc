// `formsim battery` run as a user would: a 1-seed smoke battery over two paper worlds on short
// courses, its three reports, resumption without re-running, a world that makes its worker fail,
// and bad arguments.
#include <gtest/gtest.h>

#include "shell.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using formsim::testing::scratch;
using formsim::testing::sh;
using formsim::testing::ShellResult;
using formsim::testing::slurp;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

const std::string kBin = FORMSIM_BINARY;
const std::string kSrc = FORMSIM_SOURCE_DIR;
// A paper world copied to `to`, its robot model at `robot_model` (the source tree's if empty).
void copy_world(const std::string& name, const fs::path& to, std::string robot_model = {}) {
  std::string world = slurp(kSrc + "/worlds/paper/" + name + ".yaml");
  const std::string key = "robot_model: ../../models/pioneer2dx/pioneer2dx.yaml";
  const auto pos = world.find(key);
  ASSERT_NE(pos, std::string::npos);
  if (robot_model.empty()) robot_model = kSrc + "/models/pioneer2dx/pioneer2dx.yaml";
  world.replace(pos, key.size(), "robot_model: " + robot_model);
  fs::create_directories(to.parent_path());
  std::ofstream(to) << world;
}

const std::string kShort = " --set duration.conductor_travel_m=3 --set duration.max_sim_s=15";

TEST(Battery, HelpDocumentsEveryFlag) {
  const ShellResult r = sh(kBin + " battery --help");
  EXPECT_EQ(r.status, 0);
  for (const char* flag :
       {"--seeds", "-j", "--out", "--set", "--paper-tables", "-q", "--no-report"})
    EXPECT_NE(r.output.find(flag), std::string::npos) << flag;
  EXPECT_NE(sh(kBin + " --help").output.find("battery"), std::string::npos);
}

TEST(Battery, SmokeBatteryThenResumeWithoutRerunning) {
  const fs::path d = scratch("smoke");
  const std::string cmd = kBin + " battery " + kSrc + "/worlds/paper/t1-line-n4.yaml " + kSrc +
                          "/worlds/paper/t4-diamond-to-wedge-n4.yaml --seeds 1 -j 2 --out " +
                          (d / "out").string() + kShort;
  const ShellResult r = sh(cmd);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("[2/2] "), std::string::npos) << r.output;  // progress lines

  const auto rows = lines(slurp(d / "out" / "runs.csv"));
  ASSERT_EQ(rows.size(), 3u) << slurp(d / "out" / "runs.csv");
  EXPECT_EQ(rows[0],
            "world,seed,perception,ft2_1_m,ft2_2_m,pct_in_formation_after_ft2,success,"
            "failure_reason,sim_s,wall_s");
  EXPECT_EQ(rows[1].rfind("t1-line-n4,1,", 0), 0u) << rows[1];
  EXPECT_EQ(rows[2].rfind("t4-diamond-to-wedge-n4,1,", 0), 0u) << rows[2];

  const std::string md = slurp(d / "out" / "report.md");
  EXPECT_NE(md.find("Table 1"), std::string::npos) << md;
  EXPECT_NE(md.find("Table 4"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.7 | 88.4 (4.9) |"), std::string::npos) << md;  // the paper's line
  EXPECT_NE(md.find("3.6 (0.144)"), std::string::npos) << md;

  const auto report = nlohmann::json::parse(slurp(d / "out" / "report.json"));
  ASSERT_EQ(report["worlds"].size(), 2u);
  EXPECT_EQ(report["worlds"][0]["world"], "t1-line-n4");
  EXPECT_EQ(report["worlds"][0]["runs"], 1);
  EXPECT_EQ(report["worlds"][0]["paper"]["table"], 1);
  EXPECT_EQ(report["worlds"][1]["paper"]["table"], 4);  // (its switch at 6 m is past this course)
  EXPECT_GT(report["battery"]["real_time_factor"].get<double>(), 0.0);
  EXPECT_EQ(report["battery"]["runs_done"], 2);
  EXPECT_GT(fs::file_size(d / "out" / "report.html"), 0u);  // formsim report at the end

  // Again into the same directory: nothing is run again (and, with --no-report, nothing made
  // but the three reports).
  const fs::path s1 = d / "out" / "runs" / "t1-line-n4" / "seed-1" / "summary.json";
  const fs::path s2 = d / "out" / "runs" / "t4-diamond-to-wedge-n4" / "seed-1" / "summary.json";
  const auto m1 = fs::last_write_time(s1), m2 = fs::last_write_time(s2);
  const ShellResult again = sh(cmd + " --no-report");
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_EQ(fs::last_write_time(s1), m1);
  EXPECT_EQ(fs::last_write_time(s2), m2);
  EXPECT_NE(again.output.find("2 of 2 runs already done"), std::string::npos) << again.output;
  EXPECT_EQ(lines(slurp(d / "out" / "runs.csv")), rows);
  EXPECT_EQ(
      nlohmann::json::parse(slurp(d / "out" / "report.json"))["battery"]["runs_skipped_existing"],
      2);
}

// The state and output hashes a run's summary carries do not depend on how many workers ran it.
TEST(Battery, StateAndOutputHashesDoNotDependOnTheWorkers) {
  const fs::path d = scratch("hashes");
  std::vector<std::string> hashes[2];
  for (int j = 1; j <= 2; ++j) {
    const std::string workers = j == 1 ? "1" : "2";
    const fs::path out = d / workers;
    std::string cmd = kBin;
    cmd += " battery " + kSrc + "/worlds/follow-n2.yaml --seeds 3 -q --no-report -j ";
    cmd += workers;
    cmd += " --set duration.max_sim_s=3 --out " + out.string();
    const ShellResult r = sh(cmd);
    ASSERT_EQ(r.status, 0) << r.output;
    for (int seed = 1; seed <= 3; ++seed) {
      const std::string s =
          slurp(out / "runs" / "follow-n2" / ("seed-" + std::to_string(seed)) / "summary.json");
      const std::size_t a = s.find("\"state_sha256\"");
      const std::size_t b = s.find('}', s.find("\"outputs_sha256\""));
      ASSERT_TRUE(a != std::string::npos && b != std::string::npos) << s;
      hashes[j - 1].push_back(s.substr(a, b - a));
    }
  }
  EXPECT_EQ(hashes[0], hashes[1]);
  EXPECT_NE(hashes[0][0], hashes[0][1]);  // the seeds differ, and so do their hashes
}

// A persistent worker (the default) writes what a process per run writes: one worker runs bad
// input, two worlds with two robot models and three seeds in turn, and every output file but the
// timings is the same bytes as --process-per-run's.
TEST(Battery, PersistentWorkersWriteWhatAProcessPerRunWrites) {
  const fs::path d = scratch("persistent");
  copy_world("t1-column-n4", d / "worlds" / "a-broken-model.yaml", "no/such/robot.yaml");
  copy_world("t1-line-n4", d / "worlds" / "b-line.yaml");
  copy_world("t2-circle-n6", d / "worlds" / "c-circle-25cm.yaml",
             kSrc + "/models/paper-25cm/paper-25cm.yaml");
  for (const std::string mode : {"persistent", "process-per-run"}) {
    const ShellResult r =
        sh(kBin + " battery " + (d / "worlds").string() + " --seeds 3 -j 1 -q --no-report " +
           "--set duration.max_sim_s=4 --out " + (d / mode).string() +
           (mode == "persistent" ? "" : " --process-per-run"));
    ASSERT_EQ(r.status, 0) << r.output;
  }
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(d / "persistent" / "runs")) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), d / "persistent");
    const std::string name = rel.filename().string();
    if (name == "summary.json") {
      // Wall-clock figures differ; the hashes of the state and of every output file do not.
      const auto a = nlohmann::json::parse(slurp(e.path()));
      const auto b = nlohmann::json::parse(slurp(d / "process-per-run" / rel));
      EXPECT_EQ(a["state_sha256"], b["state_sha256"]) << rel;
      EXPECT_EQ(a["outputs_sha256"], b["outputs_sha256"]) << rel;
      EXPECT_EQ(a["success"], b["success"]) << rel;
    } else if (name == "failure.txt") {
      EXPECT_NE(slurp(e.path()).find("exit status 2: "), std::string::npos) << rel;
      EXPECT_EQ(slurp(e.path()), slurp(d / "process-per-run" / rel)) << rel;
    } else {
      EXPECT_EQ(slurp(e.path()), slurp(d / "process-per-run" / rel)) << rel;
    }
    ++compared;
  }
  EXPECT_EQ(compared, 6 * 6 + 3 * 2);  // six trials' outputs; three failures and their logs
}

// `formsim worker` is the pool's: started without its socket, it says so.
TEST(Battery, TheWorkerCommandNeedsThePoolsSocket) {
  const ShellResult r = sh(kBin + " worker 3<&-");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("fd 3 is not a socket"), std::string::npos) << r.output;
  EXPECT_EQ(sh(kBin + " --help").output.find("\n  worker "), std::string::npos);  // not listed
}

TEST(Battery, FailingWorkerIsAFailedRowAndTheBatteryGoesOn) {
  const fs::path d = scratch("fail");
  // A copy of a paper world whose robot model does not exist: its worker exits with status 2.
  copy_world("t1-column-n4", d / "worlds" / "broken-model.yaml", "no/such/robot.yaml");
  copy_world("t1-line-n4", d / "worlds" / "t1-line-n4.yaml");

  // The paper's tables are not beside these worlds; they are found from the binary's tree.
  const ShellResult r = sh(kBin + " battery " + (d / "worlds").string() + " --seeds 1 -j 2" +
                           kShort + " -q --out " + (d / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto rows = lines(slurp(d / "out" / "runs.csv"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].rfind("broken-model,1,,,,,false,", 0), 0u) << rows[1];
  EXPECT_NE(rows[1].find("exit status 2: "), std::string::npos) << rows[1];
  EXPECT_NE(rows[1].find("robot.yaml"), std::string::npos) << rows[1];
  EXPECT_EQ(rows[2].rfind("t1-line-n4,1,vision,", 0), 0u) << rows[2];
  const std::string md = slurp(d / "out" / "report.md");
  EXPECT_NE(md.find("## Other worlds"), std::string::npos) << md;
  EXPECT_NE(md.find("| `broken-model` | — | — | 0/1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("## Failed runs"), std::string::npos) << md;
  EXPECT_TRUE(r.output.empty()) << r.output;  // -q
}

TEST(Battery, BadArgumentsExitWith2) {
  const fs::path d = scratch("badargs");
  const std::string out = " --out " + (d / "out").string();
  EXPECT_EQ(sh(kBin + " battery " + (d / "nope.yaml").string() + out).status, 2);
  EXPECT_EQ(sh(kBin + " battery " + kSrc + "/worlds/paper --seeds 0" + out).status, 2);
  EXPECT_EQ(sh(kBin + " battery " + kSrc + "/worlds/paper -j 0" + out).status, 2);
  EXPECT_EQ(sh(kBin + " battery " + kSrc + "/worlds/paper").status, 2);  // no --out
  EXPECT_EQ(sh(kBin + " battery " + kSrc + "/worlds/paper --set nokey" + out).status, 2);
  fs::create_directories(d / "empty");
  const ShellResult empty = sh(kBin + " battery " + (d / "empty").string() + out);
  EXPECT_EQ(empty.status, 2);
  EXPECT_NE(empty.output.find("no *.yaml"), std::string::npos) << empty.output;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(Battery, MissingPaperTablesIsAClearError) {
  // A copy of the binary outside the source tree, with worlds outside it too: nothing to find.
  const fs::path d = scratch("notables");
  fs::create_directories(d / "a" / "b" / "c");
  fs::copy_file(kBin, d / "a" / "b" / "c" / "formsim");
  fs::permissions(d / "a" / "b" / "c" / "formsim", fs::perms::owner_all);
  copy_world("t1-line-n4", d / "w" / "x" / "t1-line-n4.yaml");
  const ShellResult r = sh((d / "a" / "b" / "c" / "formsim").string() + " battery " +
                           (d / "w" / "x").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("paper-tables.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--paper-tables"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
  // Given with --paper-tables, it runs.
  const ShellResult given =
      sh((d / "a" / "b" / "c" / "formsim").string() + " battery " + (d / "w" / "x").string() +
         " --seeds 1 -q" + kShort + " --paper-tables " + kSrc + "/data/paper-tables.json --out " +
         (d / "out").string());
  EXPECT_EQ(given.status, 0) << given.output;
  EXPECT_NE(slurp(d / "out" / "report.md").find("Table 1"), std::string::npos);
  EXPECT_EQ(lines(slurp(d / "out" / "runs.csv"))[1].rfind("t1-line-n4,1,vision,", 0), 0u);
}

}  // namespace
