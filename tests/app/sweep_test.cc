// `formsim sweep` run as a user would: a real tiny sweep (follow-n2 x a 2-level factor x 1
// seed, short courses) end to end, its reports, resumption without re-running, a failed run as
// a failed row, and a bad spec rejected before anything runs.
#include <gtest/gtest.h>

#include "shell.h"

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

const std::string kBin = FORMSIM_BINARY;
const std::string kSrc = FORMSIM_SOURCE_DIR;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string c; std::getline(s, c, ',');) out.push_back(c);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

TEST(Sweep, HelpDocumentsEveryFlag) {
  const ShellResult r = sh(kBin + " sweep --help");
  EXPECT_EQ(r.status, 0);
  for (const char* flag :
       {"spec", "-j", "--out", "-q", "--list-tasks", "--task", "--task-range", "--task-from-env",
        "--chunk", "--backend", "--slurm-partition", "--slurm-time", "--slurm-cpus-per-task",
        "--slurm-mem", "--slurm-account", "--slurm-arg", "--slurm-max-running", "--formsim-bin",
        "--no-report"})
    EXPECT_NE(r.output.find(flag), std::string::npos) << flag;
  EXPECT_NE(sh(kBin + " --help").output.find("sweep"), std::string::npos);
}

// The robot forms behind its friend after about 2.5 m of conductor travel (about 8 s): with
// max_sim_s 1 the run fails (a failed row), with 15 it succeeds.
TEST(Sweep, TinySweepEndToEndThenResume) {
  const fs::path d = scratch("sweep_tiny");
  std::ofstream(d / "tiny.yaml") << "name: tiny\n"
                                 << "worlds: [" << kSrc << "/worlds/follow-n2.yaml]\n"
                                 << "seeds: 1\n"
                                 << "set: {duration.conductor_travel_m: 4}\n"
                                 << "factors:\n"
                                 << "  duration.max_sim_s: [1, 15]\n";
  const std::string cmd =
      kBin + " sweep " + (d / "tiny.yaml").string() + " -j 2 --out " + (d / "out").string();
  const ShellResult r = sh(cmd);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("[2/2] "), std::string::npos) << r.output;  // progress lines
  EXPECT_NE(r.output.find("ETA"), std::string::npos) << r.output;

  const std::string csv_text = slurp(d / "out" / "runs.csv");
  const auto rows = lines(csv_text);
  ASSERT_EQ(rows.size(), 3u) << csv_text;
  const std::vector<std::string> header = cells(rows[0]);
  const std::vector<std::string> expected_header = {"world",
                                                    "seed",
                                                    "duration.max_sim_s",
                                                    "perception",
                                                    "success",
                                                    "failure_reason",
                                                    "ft2_1_m",
                                                    "pct_in_formation_after_ft2",
                                                    "detection_precision",
                                                    "detection_recall",
                                                    "bearing_error_rad_rms",
                                                    "centroid_error_px_rms",
                                                    "sim_s",
                                                    "wall_s"};
  EXPECT_EQ(header, expected_header) << rows[0];
  const auto short_run = cells(rows[1]);
  const auto long_run = cells(rows[2]);
  ASSERT_EQ(short_run.size(), header.size()) << rows[1];
  ASSERT_EQ(long_run.size(), header.size()) << rows[2];
  EXPECT_EQ(short_run[0], "follow-n2");
  EXPECT_EQ(short_run[1], "1");
  EXPECT_EQ(short_run[2], "1");
  EXPECT_EQ(short_run[3], "vision");
  EXPECT_EQ(short_run[4], "false");
  EXPECT_EQ(short_run[5], "a formation phase never formed");
  EXPECT_EQ(short_run[6], "");    // ft2: never formed
  EXPECT_EQ(short_run[12], "1");  // sim_s
  EXPECT_EQ(long_run[2], "15");
  EXPECT_EQ(long_run[4], "true") << rows[2];
  EXPECT_EQ(long_run[5], "");
  EXPECT_GT(std::stod(long_run[6]), 0.5);  // ft2, m
  EXPECT_LT(std::stod(long_run[6]), 4.0);
  EXPECT_GT(std::stod(long_run[13]), 0.0);  // wall_s

  const std::string md = slurp(d / "out" / "report.md");
  EXPECT_NE(md.find("# formsim sweep: tiny"), std::string::npos) << md;
  EXPECT_NE(md.find("## `duration.max_sim_s`\n\n| duration.max_sim_s | runs | success rate | "
                    "ft2, m | % in formation after ft2 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 1 | 1 | 0/1: 0.00 [0.00, 0.79] | — | — |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 15 | 1 | 1/1: 1.00 [0.21, 1.00] | "), std::string::npos) << md;
  EXPECT_EQ(md.find("All combinations"), std::string::npos);  // one factor: no grid table
  EXPECT_NE(md.find("## Failed runs"), std::string::npos);
  EXPECT_NE(md.find("| `follow-n2` | duration.max_sim_s=1 | 1 | a formation phase never formed |"),
            std::string::npos)
      << md;

  const auto report = nlohmann::json::parse(slurp(d / "out" / "report.json"));
  EXPECT_EQ(report["sweep"]["runs_planned"], 2);
  EXPECT_EQ(report["sweep"]["runs_done"], 2);
  EXPECT_EQ(report["sweep"]["runs_failed"], 1);
  EXPECT_EQ(report["tables"][0]["rows"][1]["successes"], 1);
  const fs::path summary =
      d / "out" / "runs" / "follow-n2" / "duration.max_sim_s=15" / "seed-1" / "summary.json";
  ASSERT_TRUE(fs::exists(summary));
  const auto mtime = fs::last_write_time(summary);

  // Again into the same directory: nothing runs again, the rows (wall_s included) stay.
  const ShellResult again = sh(cmd);
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("2 of 2 runs already done"), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("2 skipped"), std::string::npos) << again.output;
  EXPECT_EQ(slurp(d / "out" / "runs.csv"), csv_text);
  EXPECT_EQ(fs::last_write_time(summary), mtime);
  EXPECT_EQ(
      nlohmann::json::parse(slurp(d / "out" / "report.json"))["sweep"]["runs_skipped_existing"], 2);
  for (const auto& e : fs::directory_iterator(d / "out"))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(Sweep, BadSpecFailsBeforeRunningWithEveryError) {
  const fs::path d = scratch("sweep_bad");
  const fs::path spec = d / "bad.yaml";
  std::ofstream(spec) << "worlds: [" << kSrc << "/worlds/follow-n2.yaml]\n"
                      << "seeds: 1\n"
                      << "sed: 2\n"
                      << "factors:\n"
                      << "  controller.k_bearnig: [1, 2]\n"
                      << "  radio.loss: [0.1, lots]\n";
  const ShellResult r = sh(kBin + " sweep " + spec.string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  const auto out = lines(r.output);
  ASSERT_EQ(out.size(), 3u) << r.output;
  EXPECT_EQ(out[0].rfind(spec.string() + ":3:1: error: unknown key 'sed'", 0), 0u) << out[0];
  EXPECT_EQ(out[1].rfind(spec.string() + ":5:3: error: unknown key 'k_bearnig' in 'controller'", 0),
            0u)
      << out[1];
  EXPECT_EQ(out[2], spec.string() + ":6:21: error: expected a number for 'radio.loss', got 'lots'");
  EXPECT_FALSE(fs::exists(d / "out"));

  EXPECT_EQ(
      sh(kBin + " sweep " + (d / "nope.yaml").string() + " --out " + (d / "out").string()).status,
      2);
  EXPECT_EQ(sh(kBin + " sweep " + spec.string()).status, 2);  // no --out
  EXPECT_EQ(sh(kBin + " sweep " + spec.string() + " -j 0 --out " + (d / "out").string()).status, 2);
}

// The task list and the cluster flags as a user meets them; the runs themselves are
// tests/batch/tasks_test.cc's and, through a real Slurm, tests/batch/slurm_test.sh's.
TEST(Sweep, TaskListAndClusterFlags) {
  const fs::path d = scratch("sweep_tasks");
  const fs::path spec = d / "tiny.yaml";
  std::ofstream(spec) << "name: tiny\n"
                      << "worlds: [" << kSrc << "/worlds/follow-n2.yaml]\n"
                      << "seeds: 2\n"
                      << "factors:\n"
                      << "  duration.max_sim_s: [1, 2]\n";
  const std::string sweep = kBin + " sweep " + spec.string();
  ShellResult r = sh(sweep + " --list-tasks");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto tasks = lines(r.output);
  ASSERT_EQ(tasks.size(), 4u) << r.output;
  EXPECT_EQ(tasks[0],
            "0\tfollow-n2\tduration.max_sim_s=1\t1\truns/follow-n2/duration.max_sim_s=1/seed-1");
  EXPECT_EQ(tasks[3],
            "3\tfollow-n2\tduration.max_sim_s=2\t2\truns/follow-n2/duration.max_sim_s=2/seed-2");
  EXPECT_EQ(sh(sweep + " --list-tasks").output, r.output);  // stable

  const std::string out = " --out " + (d / "out").string();
  r = sh(sweep + out + " --task 4");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("formsim sweep: error: --task '4': the plan's tasks are 0-3"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(sh(sweep + out + " --task 1 --task-range 0-1").status, 2);
  r = sh("env -u SLURM_ARRAY_TASK_ID -u JOB_COMPLETION_INDEX -u AWS_BATCH_JOB_ARRAY_INDEX " +
         sweep + out + " --task-from-env");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("none of SLURM_ARRAY_TASK_ID"), std::string::npos) << r.output;
  EXPECT_EQ(sh("SLURM_ARRAY_TASK_ID=2 " + sweep + out + " --task-from-env --chunk 2").status, 2);
  // No Slurm in PATH: a clear error, exit 2.
  r = sh("PATH=/nonexistent " + sweep + out + " --backend slurm");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--backend slurm needs sbatch"), std::string::npos) << r.output;
  EXPECT_EQ(sh(sweep + out + " --backend pbs").status, 2);
  // collect of a directory that no battery or sweep wrote.
  r = sh(kBin + " collect " + (d / "nothing").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("formsim collect: error: "), std::string::npos) << r.output;
  EXPECT_EQ(sh(kBin + " run-task " + (d / "nothing").string() + " --task 0").status, 2);
}

}  // namespace
