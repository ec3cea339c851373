// Sensors own their schedules on the physics clock: a sensor at the controller's rate updates
// exactly on the control ticks, a camera at 15 Hz beside a 10 Hz controller takes 15 frames a
// simulated second and the follower still forms up, and slower or faster sensors run too.
#include <gtest/gtest.h>

#include <cmath>

#include "eval/sensor.h"
#include "eval/trial.h"
#include "test_world.h"

namespace formsim::eval {
namespace {

// The physics steps (of `steps`) at which a schedule updates, advancing it as the loop does.
std::vector<std::int64_t> update_steps(SensorSchedule s, std::int64_t steps) {
  std::vector<std::int64_t> at;
  for (std::int64_t k = 0; k < steps; ++k)
    if (s.due(k)) {
      at.push_back(k);
      s.advance(k);
    }
  return at;
}

TEST(SensorSchedule, ControllerRateFallsOnTheControlTicks) {
  const auto at = update_steps(SensorSchedule(10.0, 240.0), 2400);
  ASSERT_EQ(at.size(), 100u);
  for (std::size_t k = 0; k < at.size(); ++k) EXPECT_EQ(at[k], static_cast<std::int64_t>(24 * k));
}

TEST(SensorSchedule, RatesThatDoNotDivideTheStepRateKeepTheirMeanRate) {
  EXPECT_EQ(update_steps(SensorSchedule(15.0, 240.0), 240).size(), 15u);
  EXPECT_EQ(update_steps(SensorSchedule(7.0, 240.0), 2400).size(), 70u);
  const auto at = update_steps(SensorSchedule(7.0, 240.0), 240);
  ASSERT_EQ(at.size(), 7u);
  // The k-th update falls at the first step at or after k / 7 s.
  for (std::size_t k = 0; k < at.size(); ++k)
    EXPECT_EQ(at[k], static_cast<std::int64_t>(std::ceil(240.0 * static_cast<double>(k) / 7.0)));
  // Faster than the physics: one update per step, never two.
  EXPECT_EQ(update_steps(SensorSchedule(500.0, 240.0), 240).size(), 240u);
}

TEST(SensorRates, Camera15HzBesideController10Hz) {
  const model::World world =
      testing::load_project_world("worlds/follow-n2.yaml", {"camera.rate_hz=15"});
  ASSERT_EQ(world.camera.rate_hz, 15.0);
  ASSERT_EQ(world.controller.rate_hz, 10.0);
  ASSERT_EQ(world.physics.step_hz, 240.0);
  TrialConfig cfg;
  cfg.seed = 1;
  Trial trial(world, cfg, testing::gl_context());
  int ticks = 0;
  while (!trial.done()) {
    trial.tick();
    ++ticks;
  }
  const io::TrialRecord rec = trial.finish();
  EXPECT_TRUE(rec.summary.success) << rec.summary.failure_reason;
  EXPECT_EQ(rec.summary.control_ticks, ticks);
  // 24 physics steps per control tick, a frame every 16 steps from step 0 on.
  const std::int64_t steps = 24LL * ticks;
  EXPECT_EQ(trial.camera_frames(), (steps + 15) / 16);
  EXPECT_NEAR(static_cast<double>(trial.camera_frames()) / rec.summary.sim_seconds, 15.0, 0.1);
  // The follower scores its friend once per frame: rows 1/15 s apart.
  ASSERT_GT(rec.perception.size(), 100u);
  EXPECT_LE(static_cast<std::int64_t>(rec.perception.size()), trial.camera_frames());
  for (std::size_t i = 1; i < rec.perception.size(); ++i)
    ASSERT_NEAR(rec.perception[i].t_s - rec.perception[i - 1].t_s, 1.0 / 15.0, 1e-9) << i;
  // Controller ticks stay at 10 Hz: one trajectory row per robot and tick.
  EXPECT_EQ(rec.trajectory.size(), 2u * static_cast<std::size_t>(ticks));
}

// A camera slower than the controller (5 Hz) and a laser faster (20 Hz), the sonar at 4 Hz and
// the odometry at 30 Hz: each keeps its own rate, and the controller, told which ticks bring no
// new frame, keeps running.
TEST(SensorRates, SlowCameraFastLaser) {
  const model::World world = testing::load_project_world(
      "worlds/follow-n2.yaml", {"camera.rate_hz=5", "laser.rate_hz=20", "sonar.rate_hz=4",
                                "odometry.rate_hz=30", "duration.max_sim_s=10"});
  Trial trial(world, TrialConfig{}, testing::gl_context());
  int ticks = 0;
  while (!trial.done()) {
    trial.tick();
    ++ticks;
  }
  const io::TrialRecord rec = trial.finish();
  EXPECT_FALSE(trial.failed()) << rec.summary.failure_reason;
  const std::int64_t steps = 24LL * ticks;  // 240 Hz physics, 10 Hz controller
  EXPECT_EQ(trial.camera_frames(), (steps + 47) / 48);
  EXPECT_EQ(trial.laser_scans(), (steps + 11) / 12);
  EXPECT_EQ(trial.sonar_scans(), (steps + 59) / 60);
  EXPECT_EQ(trial.odometry_updates(), (steps + 7) / 8);
  ASSERT_GT(rec.perception.size(), 40u);
  for (std::size_t i = 1; i < rec.perception.size(); ++i)
    ASSERT_NEAR(rec.perception[i].t_s - rec.perception[i - 1].t_s, 0.2, 1e-9) << i;
  EXPECT_EQ(rec.summary.control_ticks, ticks);
}

}  // namespace
}  // namespace formsim::eval
