// The battery's parts without GL: summary parsing, statistics over successes, the paper's rows,
// the report formats, and the process management with a shell script standing in for the
// `formsim run` worker (crash, non-zero exit, no or garbled summary.json, interruption).
// Linked against formsim_batch alone: no Bullet, EGL or OpenCV.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "batch/aggregate.h"
#include "batch/paper_tables.h"
#include "batch/plan.h"
#include "batch/pool.h"
#include "batch/reports.h"
#include "batch/runner.h"
#include "batch/stats.h"
#include "batch/summary_reader.h"
#include "core/diagnostics.h"
#include "script_worker.h"
#include "support/scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using namespace formsim;
using namespace formsim::batch;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

PaperTables paper() {
  return parse_paper_tables(slurp(fs::path(FORMSIM_SOURCE_DIR) / "data" / "paper-tables.json"));
}

using formsim::testing::scratch;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

RunRow run(const std::string& world, int seed, bool success, std::vector<std::optional<double>> ft2,
           std::optional<double> pct) {
  RunRow r;
  r.world = world;
  r.seed = seed;
  r.perception = "vision";
  r.success = success;
  r.failure_reason = success ? "" : "a formation phase never formed";
  r.ft2_m = std::move(ft2);
  r.pct_in_formation_after_ft2 = pct;
  r.sim_s = 10;
  r.wall_s = 2;
  return r;
}

TEST(Battery, ParsesSummaryWithNulls) {
  const auto r = parse_summary(
      R"({"world":"x","seed":3,"perception":"vision","sim_seconds":12.5,"wall_seconds":0.5,
          "ft2_m":[1.25,null],"pct_in_formation_after_ft2":null,"success":false,
          "failure_reason":"a formation phase never formed"})",
      "t4-x", 3);
  EXPECT_EQ(r.world, "t4-x");
  EXPECT_EQ(r.seed, 3);
  EXPECT_EQ(r.perception, "vision");
  ASSERT_EQ(r.ft2_m.size(), 2u);
  EXPECT_DOUBLE_EQ(*r.ft2_m[0], 1.25);
  EXPECT_FALSE(r.ft2_m[1]);
  EXPECT_FALSE(r.pct_in_formation_after_ft2);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure_reason, "a formation phase never formed");
  EXPECT_DOUBLE_EQ(*r.sim_s, 12.5);
  EXPECT_DOUBLE_EQ(*r.wall_s, 0.5);
}

// Which robot ran: summary.json's robot_model, into report.md and report.json.
TEST(Battery, ReportsNameTheRobotModel) {
  const auto r = parse_summary(
      R"({"robot_model":{"name":"paper-25cm","size_m":0.25},"sim_seconds":1,"wall_seconds":1,
          "ft2_m":[1.0],"pct_in_formation_after_ft2":90,"success":true})",
      "t1-line-n4", 1);
  EXPECT_EQ(r.robot_model, "paper-25cm");
  EXPECT_DOUBLE_EQ(*r.robot_size_m, 0.25);
  Totals t;
  t.planned = t.done = 1;
  const std::string md = battery_report_md(battery_plan({}, 1, {}), {r}, paper(), t);
  EXPECT_NE(md.find("No overrides. Robot: `paper-25cm` (robot-size 0.25 m)."), std::string::npos)
      << md;
  const std::string json = battery_report_json(battery_plan({}, 1, {}), {r}, paper(), t);
  EXPECT_NE(json.find(R"("robot_models": [)"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("name": "paper-25cm")"), std::string::npos) << json;
  // Summaries of before the robot was recorded name none.
  RunRow old = r;
  old.robot_model.clear();
  EXPECT_EQ(battery_report_md(battery_plan({}, 1, {}), {old}, paper(), t).find("Robot:"),
            std::string::npos);
}

TEST(Battery, GarbledSummaryThrows) {
  EXPECT_THROW(parse_summary("{\"ft2_m\": [", "w", 1), Error);
  EXPECT_THROW(parse_summary("[1, 2]", "w", 1), Error);
  EXPECT_THROW(parse_summary(R"({"ft2_m":[1],"success":true})", "w", 1), Error);  // keys missing
  EXPECT_THROW(parse_summary(R"({"ft2_m":["a"],"pct_in_formation_after_ft2":1,"success":true,
                                 "sim_seconds":1,"wall_seconds":1})",
                             "w", 1),
               Error);
}

TEST(Battery, StatIsSampleStd) {
  const Estimate none = estimate({});
  EXPECT_EQ(none.n, 0);
  EXPECT_FALSE(none.mean);
  EXPECT_FALSE(none.std);
  const Estimate one = estimate({2.0});
  EXPECT_DOUBLE_EQ(*one.mean, 2.0);
  EXPECT_FALSE(one.std);
  const Estimate s = estimate({1.0, 2.0, 3.0, 4.0});
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(*s.mean, 2.5);
  EXPECT_NEAR(*s.std, 1.2909944487, 1e-9);
}

TEST(Battery, AggregatesOverSuccessesOnly) {
  const std::vector<RunRow> runs = {
      run("a", 1, true, {1.0, 8.0}, 90.0),
      run("a", 2, true, {3.0, 10.0}, 80.0),
      run("a", 3, false, {0.5, std::nullopt}, 50.0),  // failed: left out of every mean
      [] {
        RunRow r;  // a worker that crashed: nothing but its reason
        r.world = "a";
        r.seed = 4;
        r.failure_reason = "worker exited with signal 11";
        return r;
      }(),
      run("b", 1, false, {std::nullopt}, std::nullopt),
  };
  const auto stats = aggregate(runs);
  ASSERT_EQ(stats.size(), 2u);
  const WorldStats& a = stats[0];
  EXPECT_EQ(a.world, "a");
  EXPECT_EQ(a.runs, 4);
  EXPECT_EQ(a.successes, 2);
  EXPECT_EQ(a.phases, 2);
  ASSERT_EQ(a.ft2_m.size(), 2u);
  EXPECT_DOUBLE_EQ(*a.ft2_m[0].mean, 2.0);
  EXPECT_NEAR(*a.ft2_m[0].std, std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(*a.ft2_m[1].mean, 9.0);
  EXPECT_DOUBLE_EQ(*a.pct_in_formation_after_ft2.mean, 85.0);
  EXPECT_EQ(a.pct_in_formation_after_ft2.n, 2);
  EXPECT_DOUBLE_EQ(a.times.sim_s, 30.0);  // the crashed run has no times
  EXPECT_DOUBLE_EQ(a.times.wall_s, 6.0);
  const WorldStats& b = stats[1];
  EXPECT_EQ(b.successes, 0);
  ASSERT_EQ(b.ft2_m.size(), 1u);
  EXPECT_FALSE(b.ft2_m[0].mean);
  EXPECT_FALSE(b.pct_in_formation_after_ft2.mean);
}

TEST(Battery, RunsCsvHasEmptyCellsForNulls) {
  RunRow crashed;
  crashed.world = "w";
  crashed.seed = 2;
  crashed.failure_reason = "exit status 1: a, \"quoted\" reason";
  const std::string csv = battery_runs_csv({run("w", 1, true, {0.75}, 88.5), crashed});
  const auto l = lines(csv);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0],
            "world,seed,perception,ft2_1_m,ft2_2_m,pct_in_formation_after_ft2,success,"
            "failure_reason,sim_s,wall_s");
  EXPECT_EQ(l[1], "w,1,vision,0.75,,88.5,true,,10,2");
  EXPECT_EQ(l[2], "w,2,,,,,false,\"exit status 1: a, \"\"quoted\"\" reason\",,");
}

TEST(Battery, EveryPaperWorldMapsToItsRow) {
  const PaperTables p = paper();
  EXPECT_EQ(p.rows.size(), 18u);
  std::vector<std::string> worlds;
  for (const auto& e : fs::directory_iterator(fs::path(FORMSIM_SOURCE_DIR) / "worlds" / "paper"))
    if (e.path().extension() == ".yaml") worlds.push_back(e.path().stem().string());
  ASSERT_EQ(worlds.size(), 18u);
  std::set<const PaperRow*> rows;
  for (const auto& w : worlds) {
    const PaperRow* r = paper_row_for(p, w);
    ASSERT_NE(r, nullptr) << w;
    EXPECT_EQ(r->table, w[1] - '0') << w;
    rows.insert(r);
  }
  EXPECT_EQ(rows.size(), 18u);  // one world per row

  const PaperRow* line = paper_row_for(p, "t1-line-n4");
  EXPECT_EQ(line->label, "line");
  EXPECT_DOUBLE_EQ(*line->ft2_m, 0.7);
  EXPECT_DOUBLE_EQ(*line->pct, 88.4);
  EXPECT_DOUBLE_EQ(*line->pct_std, 4.9);
  const PaperRow* circle = paper_row_for(p, "t3-circle-n6-conductor-out");
  EXPECT_EQ(circle->label, "circle, 1 out");
  EXPECT_DOUBLE_EQ(*circle->ft2_2_m, 8.9);
  const PaperRow* dw = paper_row_for(p, "t4-diamond-to-wedge-n4");
  EXPECT_EQ(dw->label, "diamond → wedge");
  EXPECT_DOUBLE_EQ(*dw->ft2_m, 3.6);
  EXPECT_DOUBLE_EQ(*dw->ft2_std, 0.144);
  EXPECT_EQ(paper_row_for(p, "t5-column-wall1-n4")->label, "column, wall1");
  EXPECT_EQ(paper_row_for(p, "t5-diamond-obstacles-n4")->label, "diamond, obstacles");
  EXPECT_DOUBLE_EQ(*paper_row_for(p, "t5-line-wall2-n4")->ft2_2_m, 14.7);
  for (const char* other : {"demo-diamond-n4", "t1-line-n6", "t1-line-n4-lowres", "t3-circle-n6"})
    EXPECT_EQ(paper_row_for(p, other), nullptr) << other;
}

TEST(Battery, ReportMarkdownHasThePaperLayout) {
  const PaperTables p = paper();
  const std::vector<RunRow> runs = {
      run("demo-diamond-n4", 1, true, {2.0}, 100.0),
      run("t1-line-n4", 1, true, {1.0}, 80.0),
      run("t1-line-n4", 2, false, {std::nullopt}, std::nullopt),
      run("t4-diamond-to-wedge-n4", 1, true, {3.5, 8.0}, 70.0),
      run("t4-diamond-to-wedge-n4", 2, true, {3.7, 8.4}, 75.0),
  };
  Totals t;
  t.jobs = 2;
  t.planned = 6;
  t.done = 5;
  t.failed = 1;
  const std::string md = battery_report_md(battery_plan({}, 2, {}), runs, p, t);
  EXPECT_NE(md.find("## Table 1: Stability, averaged over 10 runs for each formation."),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| line (`t1-line-n4`) | 1.00 (—) | 80.0 (—) | 1/2 | 0.7 | 88.4 (4.9) | 10 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("## Table 4: Switching"), std::string::npos) << md;
  EXPECT_NE(md.find("| diamond → wedge (`t4-diamond-to-wedge-n4`) | 3.60 (0.141) | 8.20 (0.283) | "
                    "2/2 | 3.6 (0.144) | 8.3 (0.089) | 10 |"),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("## Table 2"), std::string::npos);  // no worlds of it
  EXPECT_NE(md.find("## Other worlds"), std::string::npos);
  EXPECT_NE(md.find("| `demo-diamond-n4` | 2.00 (—) | 100.0 (—) | 1/1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("over its successful runs"), std::string::npos);
  EXPECT_NE(md.find("| `t1-line-n4` | 2 | a formation phase never formed |"), std::string::npos);
}

TEST(Battery, ExpandsDirectoriesAndRejectsBadPaths) {
  const fs::path d = scratch("expand");
  fs::create_directories(d / "w" / "sub");
  for (const char* f : {"w/b.yaml", "w/a.yaml", "w/notes.txt", "w/sub/c.yaml", "x/a.yaml"}) {
    fs::create_directories((d / f).parent_path());
    std::ofstream(d / f) << "name: x\n";
  }
  const auto files = expand_world_paths({(d / "w").string(), (d / "w" / "a.yaml").string()});
  ASSERT_EQ(files.size(), 2u);  // non-recursive, the duplicate dropped, sorted by name
  EXPECT_EQ(files[0].filename(), "a.yaml");
  EXPECT_EQ(files[1].filename(), "b.yaml");
  EXPECT_THROW(expand_world_paths({(d / "nope.yaml").string()}), ArgError);
  EXPECT_THROW(expand_world_paths({(d / "w").string(), (d / "x" / "a.yaml").string()}),
               ArgError);  // two worlds named a
  fs::create_directories(d / "empty");
  EXPECT_THROW(expand_world_paths({(d / "empty").string()}), ArgError);
  EXPECT_THROW(expand_world_paths({}), ArgError);
}

TEST(Battery, FindsPaperTablesBesideTheWorlds) {
  const fs::path src = FORMSIM_SOURCE_DIR;
  const auto found = find_paper_tables({src / "worlds" / "paper" / "t1-line-n4.yaml"}, {});
  ASSERT_TRUE(found);
  EXPECT_TRUE(fs::equivalent(*found, src / "data" / "paper-tables.json"));
  const fs::path d = scratch("find");
  std::vector<fs::path> searched;
  EXPECT_FALSE(find_paper_tables({d / "a" / "w.yaml"}, d / "x" / "y" / "z" / "formsim", &searched));
  EXPECT_EQ(searched.size(), 2u);
}

TEST(BatteryPlan, AWorldBySeedGridWithoutFactors) {
  const Plan plan = battery_plan({"w/b.yaml", "w/a.yaml"}, 2, {"radio.loss=0.1"});
  EXPECT_TRUE(plan.is_battery());
  EXPECT_STREQ(tool_name(plan), "battery");
  EXPECT_EQ(plan.seeds, (std::vector<int>{1, 2}));
  const auto jobs = jobs_of(plan, "out");
  ASSERT_EQ(jobs.size(), 4u);  // world (by name), then seed
  EXPECT_EQ(jobs[0].world, "a");
  EXPECT_EQ(jobs[0].file, fs::path("w/a.yaml"));
  EXPECT_EQ(jobs[1].seed, 2);
  EXPECT_EQ(jobs[1].dir, fs::path("out/runs/a/seed-2"));  // no combination directory
  EXPECT_EQ(jobs[2].world, "b");
  EXPECT_EQ(jobs[3].sets, (std::vector<std::string>{"radio.loss=0.1"}));
  EXPECT_TRUE(jobs[3].levels.empty());
  EXPECT_EQ(jobs[3].label, "");
  EXPECT_THROW(battery_plan({"w/a.yaml"}, 0, {}), ArgError);
}

// ---------------------------------------------------------------------------------------------
// Process management, with a script as the worker: `SCRIPT run WORLD --out DIR --seed S -q`.

const char* kFakeWorker = R"(#!/bin/sh
ulimit -c 0
world=$(basename "$2" .yaml); out=$4; seed=$6
printf '%s\n' "${LP_NUM_THREADS:-unset}" > "$out/lp"
printf '%s\n' "${GLIBC_TUNABLES:-unset}" > "$out/tunables"
case "$world" in
  crash) kill -SEGV $$ ;;
  exit1) echo "first line" >&2; echo "boom: it broke" >&2; exit 1 ;;
  nosummary) exit 0 ;;
  garbled) printf '{"ft2_m": [' > "$out/summary.json"; exit 0 ;;
  slow) sleep 1 ;;
  fds) for f in /proc/$$/fd/*; do readlink "$f"; done > "$out/fds" ;;
esac
printf '{"world":"%s","seed":%s,"perception":"vision","sim_seconds":10,"wall_seconds":2,"ft2_m":[1.5],"pct_in_formation_after_ft2":90,"success":true,"failure_reason":""}\n' "$world" "$seed" > "$out/summary.json"
)";

struct FakeBattery {
  fs::path dir;
  std::vector<fs::path> worlds;
  int seeds = 1;
  RunOptions options;
  explicit FakeBattery(const std::string& name, const std::vector<std::string>& names) {
    dir = scratch(name);
    const fs::path exe = dir / "fake-formsim";
    std::ofstream(exe) << kFakeWorker;
    fs::permissions(exe, fs::perms::owner_all);
    std::vector<std::string> paths;
    for (const auto& w : names) {
      std::ofstream(dir / (w + ".yaml")) << "name: " << w << "\n";
      paths.push_back((dir / (w + ".yaml")).string());
    }
    worlds = expand_world_paths(paths);
    options.out = dir / "out";
    options.command = script_worker(exe);
    options.paper = paper();
    options.quiet = true;
  }
  Plan plan() const { return battery_plan(worlds, seeds, {}); }
  int run() const { return run_plan(plan(), options); }
  fs::path run_dir(const std::string& world, int seed) const {
    return options.out / "runs" / world / ("seed-" + std::to_string(seed));
  }
};

TEST(BatteryProcesses, FailuresAreRowsWithReasonsAndTheBatteryGoesOn) {
  FakeBattery b("failures", {"crash", "exit1", "garbled", "good", "nosummary"});
  b.seeds = 2;
  b.options.jobs = 3;
  ASSERT_EQ(b.run(), 0);
  const auto l = lines(slurp(b.options.out / "runs.csv"));
  ASSERT_EQ(l.size(), 11u);
  EXPECT_EQ(l[1].rfind("crash,1,,,,,false,worker exited with signal 11", 0), 0u) << l[1];
  EXPECT_EQ(l[3], "exit1,1,,,,,false,exit status 1: boom: it broke,,");
  EXPECT_EQ(l[5].rfind("garbled,1,,,,,false,\"garbled summary.json: not JSON", 0), 0u) << l[5];
  EXPECT_EQ(l[7], "good,1,vision,1.5,,90,true,,10,2");
  EXPECT_EQ(l[8], "good,2,vision,1.5,,90,true,,10,2");
  EXPECT_EQ(l[9], "nosummary,1,,,,,false,worker wrote no summary.json,,");
  // -j above 1: llvmpipe limited to one thread per worker.
  EXPECT_EQ(slurp(b.run_dir("good", 1) / "lp"), "1\n");
  EXPECT_EQ(slurp(b.run_dir("exit1", 1) / "worker.log"), "first line\nboom: it broke\n");
  EXPECT_FALSE(fs::exists(b.run_dir("good", 1) / "worker.log"));  // empty logs are not kept
  const std::string json = slurp(b.options.out / "report.json");
  EXPECT_NE(json.find("\"runs_failed\": 8"), std::string::npos) << json;
  EXPECT_NE(json.find("\"real_time_factor\": 5.0"), std::string::npos) << json;
  for (const auto& e : fs::directory_iterator(b.options.out))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();

  // Again: the runs with a summary.json are kept, the others run again.
  const auto mtime = fs::last_write_time(b.run_dir("good", 1) / "summary.json");
  fs::remove(b.run_dir("crash", 2) / "lp");
  fs::remove(b.run_dir("good", 2) / "lp");
  ASSERT_EQ(b.run(), 0);
  EXPECT_EQ(fs::last_write_time(b.run_dir("good", 1) / "summary.json"), mtime);
  EXPECT_FALSE(fs::exists(b.run_dir("good", 2) / "lp"));
  EXPECT_TRUE(fs::exists(b.run_dir("crash", 2) / "lp"));
  // Skipped: good x 2 (a garbled summary.json does not count as done).
  EXPECT_NE(slurp(b.options.out / "report.json").find("\"runs_skipped_existing\": 2"),
            std::string::npos);
  EXPECT_EQ(lines(slurp(b.options.out / "runs.csv")).size(), 11u);
}

// The worker holds its log as stdout and stderr only: the descriptors the pool opened to set
// them up are not handed on.
TEST(BatteryProcesses, TheWorkerGetsItsLogAsStdoutAndStderrOnly) {
  FakeBattery b("fds", {"fds"});
  ASSERT_EQ(b.run(), 0);
  const auto targets = lines(slurp(b.run_dir("fds", 1) / "fds"));
  int log = 0;
  for (const auto& t : targets) log += t.size() >= 10 && t.ends_with("/worker.log");
  EXPECT_EQ(log, 2) << slurp(b.run_dir("fds", 1) / "fds");
}

TEST(BatteryProcesses, OneJobLeavesLpNumThreadsAlone) {
  FakeBattery b("onejob", {"good"});
  b.seeds = 1;
  b.options.jobs = 1;
  ::unsetenv("LP_NUM_THREADS");
  ASSERT_EQ(b.run(), 0);
  EXPECT_EQ(slurp(b.run_dir("good", 1) / "lp"), "unset\n");
}

TEST(BatteryProcesses, WorkersGetHugePagesForMallocUnlessTunablesAreSet) {
  ::unsetenv("GLIBC_TUNABLES");
  FakeBattery a("tunables", {"good"});
  a.seeds = 1;
  ASSERT_EQ(a.run(), 0);
  EXPECT_EQ(slurp(a.run_dir("good", 1) / "tunables"), "glibc.malloc.hugetlb=1\n");

  ::setenv("GLIBC_TUNABLES", "glibc.malloc.arena_max=2", 1);
  FakeBattery b("tunables_kept", {"good"});
  b.seeds = 1;
  ASSERT_EQ(b.run(), 0);
  ::unsetenv("GLIBC_TUNABLES");
  EXPECT_EQ(slurp(b.run_dir("good", 1) / "tunables"), "glibc.malloc.arena_max=2\n");
}

// Runs the battery in a child process, sends it `interrupts` SIGINTs once the first worker has
// started, and returns its exit status.
int interrupted_battery(const FakeBattery& b, int interrupts) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    int rc = 1;
    try {
      rc = b.run();
    } catch (...) {
    }
    ::_exit(rc);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!fs::exists(b.run_dir("slow", 1) / "lp") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  for (int i = 0; i < interrupts; ++i) {
    ::kill(pid, SIGINT);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(BatteryProcesses, InterruptWaitsForRunningWorkersAndReports) {
  FakeBattery b("interrupt", {"slow", "slow2", "slow3"});
  b.seeds = 1;
  b.options.jobs = 1;
  EXPECT_EQ(interrupted_battery(b, 1), 130);
  const auto l = lines(slurp(b.options.out / "runs.csv"));
  ASSERT_EQ(l.size(), 2u);  // the running worker finished; no other was started
  EXPECT_EQ(l[1].rfind("slow,1,vision,1.5,", 0), 0u);
  EXPECT_FALSE(fs::exists(b.run_dir("slow2", 1)));
  EXPECT_NE(slurp(b.options.out / "report.json").find("\"interrupted\": true"), std::string::npos);
  EXPECT_NE(slurp(b.options.out / "report.md").find("1 of 3 runs done (interrupted)"),
            std::string::npos);
  // Resumed, it does the rest.
  ASSERT_EQ(b.run(), 0);
  EXPECT_EQ(lines(slurp(b.options.out / "runs.csv")).size(), 4u);
}

TEST(BatteryProcesses, SecondInterruptStopsRunningWorkers) {
  FakeBattery b("interrupt2", {"slow", "slow2"});
  b.seeds = 1;
  b.options.jobs = 1;
  EXPECT_EQ(interrupted_battery(b, 2), 130);
  // The running worker was stopped, not waited for: it wrote no summary.
  EXPECT_EQ(lines(slurp(b.options.out / "runs.csv")).size(), 1u);  // header only
  EXPECT_FALSE(fs::exists(b.run_dir("slow", 1) / "summary.json"));
}

TEST(BatteryProcesses, TheReportsAreRebuiltFromRunsAlone) {
  FakeBattery b("rebuild", {"crash", "garbled", "good"});
  b.seeds = 2;
  b.options.jobs = 2;
  ASSERT_EQ(b.run(), 0);
  const std::string csv = slurp(b.options.out / "runs.csv");
  const auto json = nlohmann::json::parse(slurp(b.options.out / "report.json"));
  // A worker's failure is kept beside its run, so that runs/ tells the whole story.
  EXPECT_EQ(slurp(b.run_dir("crash", 1) / "failure.txt").rfind("worker exited with signal 11", 0),
            0u);
  EXPECT_FALSE(fs::exists(b.run_dir("good", 1) / "failure.txt"));
  for (const char* f : {"runs.csv", "report.json", "report.md"}) fs::remove(b.options.out / f);

  Invocation inv;
  inv.jobs = 2;
  const Collected c = write_reports(b.plan(), b.options.out, inv, paper());
  EXPECT_EQ(c.totals.planned, 6);
  EXPECT_EQ(c.totals.done, 6);
  EXPECT_EQ(c.totals.failed, 4);
  EXPECT_EQ(slurp(b.options.out / "runs.csv"), csv);
  const auto again = nlohmann::json::parse(slurp(b.options.out / "report.json"));
  EXPECT_EQ(again["worlds"], json["worlds"]);
  EXPECT_EQ(again["battery"]["runs_failed"], 4);
  EXPECT_NE(slurp(b.options.out / "report.md").find("6 of 6 runs done, 2 successful, 4 failed."),
            std::string::npos);

  // A run that is not done (no summary.json, no recorded failure) is no row.
  fs::remove_all(b.run_dir("crash", 2));
  EXPECT_EQ(write_reports(b.plan(), b.options.out, inv, paper()).totals.done, 5);
}

// ---------------------------------------------------------------------------------------------
// Persistent workers (PoolOptions::server), with a script that serves batch/worker_protocol.h on
// fd 3 and runs each job as kFakeWorker does.

const char* kFakeServer = R"(#!/bin/sh
ulimit -c 0
run_job() {
  exec >"$log" 2>&1
  printf '%s\n' $$ > "$out/pid"
  printf '%s\n' "${LP_NUM_THREADS:-unset}" > "$out/lp"
  case "$world" in
    crash|*crash-always) kill -SEGV $$ ;;
    *crash-once) if [ ! -e "$out/crashed" ]; then : > "$out/crashed"; kill -SEGV $$; fi ;;
    exit1) echo "first line" >&2; echo "boom: it broke" >&2; echo "done 1" >&3; return ;;
    nosummary) echo "done 0" >&3; return ;;
    garbled) printf '{"ft2_m": [' > "$out/summary.json"; echo "done 0" >&3; return ;;
    badanswer) echo "finished!" >&3; sleep 5; return ;;
    slow) sleep 1 ;;
  esac
  printf '{"world":"%s","seed":%s,"perception":"vision","sim_seconds":10,"wall_seconds":2,"ft2_m":[1.5],"pct_in_formation_after_ft2":90,"success":true,"failure_reason":""}\n' "$world" "$seed" > "$out/summary.json"
  case "$world" in
    *-ends) echo "done 0 last" >&3; exit 0 ;;  # its last run, as a worker's that ran plugins
  esac
  echo "done 0" >&3
}
n=0
while IFS= read -r line <&3; do
  case $line in
    "log "*) log=${line#log }; n=0 ;;
    "arg "*) n=$((n + 1)); v=${line#arg }
             case $n in 2) world=$(basename "$v" .yaml) ;; 4) out=$v ;; 6) seed=$v ;; esac ;;
    end) run_job ;;
    *) exit 3 ;;
  esac
done
)";

struct FakeServedBattery : FakeBattery {
  FakeServedBattery(const std::string& name, const std::vector<std::string>& names)
      : FakeBattery(name, names) {
    const fs::path exe = dir / "fake-formsim-worker";
    std::ofstream(exe) << kFakeServer;
    fs::permissions(exe, fs::perms::owner_all);
    options.server = {exe.string()};
  }
  std::string pid(const std::string& world, int seed) const {
    return slurp(run_dir(world, seed) / "pid");
  }
};

TEST(BatteryWorkers, OneWorkerRunsJobAfterJob) {
  FakeServedBattery b("served", {"good", "other"});
  b.seeds = 2;
  b.options.jobs = 1;
  ASSERT_EQ(b.run(), 0);
  const auto l = lines(slurp(b.options.out / "runs.csv"));
  ASSERT_EQ(l.size(), 5u);
  EXPECT_EQ(l[1], "good,1,vision,1.5,,90,true,,10,2");
  EXPECT_EQ(l[4], "other,2,vision,1.5,,90,true,,10,2");
  EXPECT_FALSE(b.pid("good", 1).empty());
  for (const auto& [w, s] : {std::pair{"good", 2}, {"other", 1}, {"other", 2}})
    EXPECT_EQ(b.pid(w, s), b.pid("good", 1)) << w << " " << s;
  EXPECT_FALSE(fs::exists(b.run_dir("good", 1) / "worker.log"));  // empty logs are not kept
}

TEST(BatteryWorkers, FailuresAreRowsAndADeadWorkerIsReplaced) {
  FakeServedBattery b("served_failures",
                      {"crash", "exit1", "garbled", "good", "good-ends", "good-next", "nosummary"});
  b.options.jobs = 1;
  ASSERT_EQ(b.run(), 0);
  const auto l = lines(slurp(b.options.out / "runs.csv"));
  ASSERT_EQ(l.size(), 8u);
  EXPECT_EQ(l[1].rfind("crash,1,,,,,false,worker exited with signal 11", 0), 0u) << l[1];
  EXPECT_EQ(l[2], "exit1,1,,,,,false,exit status 1: boom: it broke,,");
  EXPECT_EQ(l[3].rfind("garbled,1,,,,,false,\"garbled summary.json: not JSON", 0), 0u) << l[3];
  EXPECT_EQ(l[4], "good,1,vision,1.5,,90,true,,10,2");
  EXPECT_EQ(l[5], "good-ends,1,vision,1.5,,90,true,,10,2");
  EXPECT_EQ(l[6], "good-next,1,vision,1.5,,90,true,,10,2");
  EXPECT_EQ(l[7], "nosummary,1,,,,,false,worker wrote no summary.json,,");
  EXPECT_EQ(slurp(b.run_dir("exit1", 1) / "worker.log"), "first line\nboom: it broke\n");
  // The crash took its worker with it; the next one ran exit1 to good-ends, which ended it.
  EXPECT_NE(b.pid("exit1", 1), b.pid("crash", 1));
  EXPECT_EQ(b.pid("good", 1), b.pid("exit1", 1));
  EXPECT_EQ(b.pid("good-ends", 1), b.pid("exit1", 1));
  EXPECT_NE(b.pid("good-next", 1), b.pid("good-ends", 1));
  EXPECT_EQ(b.pid("nosummary", 1), b.pid("good-next", 1));
}

// A reused worker that dies by a signal: its job runs once more in a new worker, and says so.
// b-crash-once crashes only the first time: it succeeds on its second go. c-crash-always
// crashes again in its new worker, where it is the first job: a failed row.
TEST(BatteryWorkers, AJobWhoseReusedWorkerCrashedRunsOnceMore) {
  FakeServedBattery b("served_retry", {"a-good", "b-crash-once", "c-crash-always", "z-good"});
  b.options.jobs = 1;
  ASSERT_EQ(b.run(), 0);
  const auto l = lines(slurp(b.options.out / "runs.csv"));
  ASSERT_EQ(l.size(), 5u);
  EXPECT_EQ(l[1], "a-good,1,vision,1.5,,90,true,,10,2");
  EXPECT_EQ(l[2], "b-crash-once,1,vision,1.5,,90,true,,10,2");
  EXPECT_EQ(l[3].rfind("c-crash-always,1,,,,,false,worker exited with signal 11", 0), 0u) << l[3];
  EXPECT_EQ(l[4], "z-good,1,vision,1.5,,90,true,,10,2");
  EXPECT_EQ(slurp(b.run_dir("b-crash-once", 1) / "worker-crash.txt"),
            "worker exited with signal 11 (Segmentation fault) after 1 earlier run(s) in it; the "
            "run went again in a new worker\n");
  EXPECT_FALSE(fs::exists(b.run_dir("b-crash-once", 1) / "failure.txt"));
  EXPECT_TRUE(fs::exists(b.run_dir("c-crash-always", 1) / "worker-crash.txt"));
  EXPECT_TRUE(fs::exists(b.run_dir("c-crash-always", 1) / "failure.txt"));
  EXPECT_FALSE(fs::exists(b.run_dir("a-good", 1) / "worker-crash.txt"));
  EXPECT_NE(b.pid("b-crash-once", 1), b.pid("a-good", 1));
  // Run again: the failed run goes again, its old records removed first; as the first job of
  // a new worker its crash is its own (no second go).
  ASSERT_EQ(b.run(), 0);
  EXPECT_TRUE(fs::exists(b.run_dir("c-crash-always", 1) / "failure.txt"));
  EXPECT_FALSE(fs::exists(b.run_dir("c-crash-always", 1) / "worker-crash.txt"));
  EXPECT_TRUE(fs::exists(b.run_dir("b-crash-once", 1) / "worker-crash.txt"));  // not run again
}

TEST(BatteryWorkers, AGarbledAnswerFailsTheJobAndEndsTheWorker) {
  FakeServedBattery b("served_badanswer", {"badanswer", "good"});
  b.options.jobs = 1;
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(b.run(), 0);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(4));  // not waited for
  const auto l = lines(slurp(b.options.out / "runs.csv"));
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[1], "badanswer,1,,,,,false,bad worker reply 'finished!',,");
  EXPECT_EQ(l[2], "good,1,vision,1.5,,90,true,,10,2");
  EXPECT_NE(b.pid("good", 1), b.pid("badanswer", 1));
}

TEST(BatteryWorkers, AWorkerThatCannotStartFailsEachJobItWasGiven) {
  FakeServedBattery b("served_noexec", {"good", "other"});
  b.options.server = {(b.dir / "no-such-worker").string()};
  b.options.jobs = 2;
  ASSERT_EQ(b.run(), 0);
  const auto l = lines(slurp(b.options.out / "runs.csv"));
  ASSERT_EQ(l.size(), 3u);
  for (const auto& row : {l[1], l[2]})
    EXPECT_NE(row.find(",false,exit status 127: formsim battery: cannot execute "),
              std::string::npos)
        << row;
}

TEST(BatteryWorkers, InterruptsWaitForOrStopTheRunningJobs) {
  FakeServedBattery a("served_interrupt", {"slow", "slow2", "slow3"});
  a.options.jobs = 1;
  EXPECT_EQ(interrupted_battery(a, 1), 130);
  auto l = lines(slurp(a.options.out / "runs.csv"));
  ASSERT_EQ(l.size(), 2u);  // the running job finished; no other was sent
  EXPECT_EQ(l[1].rfind("slow,1,vision,1.5,", 0), 0u);
  EXPECT_FALSE(fs::exists(a.run_dir("slow2", 1)));
  ASSERT_EQ(a.run(), 0);  // resumed, it does the rest
  EXPECT_EQ(lines(slurp(a.options.out / "runs.csv")).size(), 4u);

  FakeServedBattery b("served_interrupt2", {"slow", "slow2"});
  b.options.jobs = 1;
  EXPECT_EQ(interrupted_battery(b, 2), 130);
  EXPECT_EQ(lines(slurp(b.options.out / "runs.csv")).size(), 1u);  // header only
  EXPECT_FALSE(fs::exists(b.run_dir("slow", 1) / "summary.json"));
}

TEST(BatteryProcesses, ThePoolRunsWhatTheWorkerCommandSays) {
  FakeBattery b("command", {"good", "other"});
  // Not `formsim run`'s flags at all: the pool knows only the argv the command returns.
  b.options.command = [](const Job& job) -> std::vector<std::string> {
    if (job.world == "other") return {"/nonexistent/formsim-worker"};
    return {
        "/bin/sh", "-c",
        "printf '{\"ft2_m\":[2.5],\"pct_in_formation_after_ft2\":75,\"success\":true,"
        "\"sim_seconds\":4,\"wall_seconds\":1,\"perception\":\"oracle\"}' > \"$0/summary.json\"",
        job.dir.string()};
  };
  ASSERT_EQ(b.run(), 0);
  const auto l = lines(slurp(b.options.out / "runs.csv"));
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[1], "good,1,oracle,2.5,,75,true,,4,1");
  EXPECT_EQ(l[2],
            "other,1,,,,,false,exit status 127: formsim battery: cannot execute "
            "/nonexistent/formsim-worker: No such file or directory,,");

  PoolOptions no_command;
  EXPECT_THROW(run_pool(jobs_of(b.plan(), b.options.out), no_command), Error);
  b.options.jobs = 0;
  EXPECT_THROW(b.run(), ArgError);
}

}  // namespace
