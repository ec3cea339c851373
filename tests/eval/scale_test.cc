// The 32-robot column (worlds/scale/column-n32.yaml) closed loop with rendering and blob
// detection: it must form and finish its course. Its 31-link friend chain is where a follower's
// lag grows link by link (a feed-forward filtered slower than the friend track snaked the tail
// 10 deg off and it never formed); the paper's worlds chain at most five.
// Success only: its speed is benchmarks/trial_bench's business, never asserted here.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "eval/trial.h"
#include "test_world.h"

namespace formsim::eval {
namespace {

class ColumnN32 : public ::testing::TestWithParam<int> {};

TEST_P(ColumnN32, Forms) {
  const model::World world = testing::load_project_world("worlds/scale/column-n32.yaml");
  ASSERT_EQ(world.robots.size(), 32u);
  TrialConfig cfg;
  cfg.seed = static_cast<std::uint64_t>(GetParam());
  cfg.record_trajectory = false;
  Trial trial(world, cfg, testing::gl_context());
  const io::TrialRecord rec = trial.run();
  EXPECT_TRUE(rec.summary.success) << "seed " << GetParam() << ": " << rec.summary.failure_reason;
  EXPECT_EQ(rec.summary.ft2_m.size(), 1u);
}

INSTANTIATE_TEST_SUITE_P(Scale, ColumnN32, ::testing::Values(1, 2));

}  // namespace
}  // namespace formsim::eval
