// The `formsim run` command line that batteries and sweeps hand to their pool (no binary run:
// tests/app/battery_test.cc and sweep_test.cc run it for real).
#include "app/worker_command.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using namespace formsim;

batch::Job job() {
  batch::Job j;
  j.world = "demo";
  j.file = "worlds/demo.yaml";
  j.seed = 7;
  j.sets = {"duration.max_sim_s=60", "perception=oracle"};
  j.levels = {"oracle"};
  j.dir = "out/runs/demo/perception=oracle/seed-7";
  j.label = "perception=oracle";
  return j;
}

TEST(WorkerCommand, IsFormsimRunWithTheJobsOutputSeedAndOverrides) {
  EXPECT_EQ(
      app::run_worker_argv("/usr/bin/formsim", job()),
      (std::vector<std::string>{"/usr/bin/formsim", "run", "worlds/demo.yaml", "--out",
                                "out/runs/demo/perception=oracle/seed-7", "--seed", "7", "-q",
                                "--set", "duration.max_sim_s=60", "--set", "perception=oracle"}));
  batch::Job bare = job();
  bare.sets.clear();
  EXPECT_EQ(app::run_worker_argv("f", bare).size(), 8u);  // no --set
}

TEST(WorkerCommand, RunsThisBinaryByDefault) {
  const auto argv = app::run_worker_command()(job());
  ASSERT_FALSE(argv.empty());
  EXPECT_EQ(argv.front(), "/proc/self/exe");
  EXPECT_EQ(argv, app::run_worker_argv("/proc/self/exe", job()));
  EXPECT_EQ(app::run_worker_command("/opt/formsim")(job()).front(), "/opt/formsim");
}

}  // namespace
