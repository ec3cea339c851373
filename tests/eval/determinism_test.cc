// Same world and seed give the same trajectory, byte for byte; another seed gives another one.
#include <gtest/gtest.h>

#include "eval/trial.h"
#include "test_world.h"

namespace formsim::eval {
namespace {

std::string run_csv(std::uint64_t seed) {
  const model::World world =
      testing::load_project_world("worlds/demo-diamond-n4.yaml", {"duration.max_sim_s=8"});
  TrialConfig cfg;
  cfg.seed = seed;
  Trial trial(world, cfg, testing::gl_context());
  const io::TrialRecord rec = trial.run();
  EXPECT_FALSE(trial.failed()) << rec.summary.failure_reason;
  return io::trajectory_csv(rec.trajectory);
}

TEST(Determinism, SameSeedSameBytes) {
  const std::string a = run_csv(7);
  const std::string b = run_csv(7);
  EXPECT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "trajectories differ";
}

TEST(Determinism, OtherSeedOtherTrajectory) { EXPECT_NE(run_csv(7), run_csv(8)); }

}  // namespace
}  // namespace formsim::eval
