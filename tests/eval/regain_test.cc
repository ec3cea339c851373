// Line of sight regained, not waited for: a follower whose friend is hidden behind a round
// obstacle moves until it sees it, and never turns in place for more than a few seconds without
// translating. The same world with the regain behaviour off (the controller before it) spins
// in place and never sees its friend, so that the test can tell the two apart. The behaviour is
// off by default (control::RegainDef: the paper battery lost with it on); the test turns it on.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "control/fredslund_mataric.h"
#include "eval/trial.h"
#include "eval/trial_params.h"
#include "test_world.h"

namespace formsim::eval {
namespace {

struct Outcome {
  double first_seen_s = -1.0;   // when robot 2 first saw its friend (-1: never)
  double longest_spin_s = 0.0;  // the longest spell of turning without translating
};

Outcome run(bool regain) {
  const model::World world =
      testing::load_project_world("tests/eval/data/hidden-friend-cylinder.yaml");
  control::ControllerParams params = controller_params_for(world);
  params.def.regain.enabled = regain;
  TrialConfig cfg;
  cfg.seed = 1;
  cfg.make_controller = [&](int id) -> std::unique_ptr<formsim::Controller> {
    return std::make_unique<control::FredslundMataric>(params, id, world.formation.initial, 0.0);
  };
  Trial trial(world, cfg, testing::gl_context());
  Outcome o;
  const double dt = 1.0 / world.controller.rate_hz;
  Pose2 last = trial.physics().robot_pose_W(1);
  double spin_s = 0.0;
  while (!trial.done()) {
    trial.tick();
    const Pose2 now = trial.physics().robot_pose_W(1);
    const double moved_m = (now.position() - last.position()).norm();
    const double turned_rad = std::abs(wrap_angle_rad(now.yaw_rad - last.yaw_rad));
    // Turning in place: faster than 0.1 rad/s while moving slower than 2 cm/s.
    spin_s = turned_rad > 0.1 * dt && moved_m < 0.02 * dt ? spin_s + dt : 0.0;
    o.longest_spin_s = std::max(o.longest_spin_s, spin_s);
    last = now;
    if (o.first_seen_s < 0 && testing::fm_state(trial.robots()[1]).friend_seen)
      o.first_seen_s = trial.time_s();
  }
  EXPECT_FALSE(trial.failed());
  return o;
}

TEST(Regain, FollowerMovesToSeeAFriendHiddenBehindAnObstacle) {
  const Outcome o = run(true);
  EXPECT_GE(o.first_seen_s, 0.0) << "never saw its friend";
  EXPECT_LE(o.first_seen_s, 30.0);
  EXPECT_LE(o.longest_spin_s, 6.0);
}

TEST(Regain, WithoutItTheFollowerSpinsInPlace) {
  const Outcome o = run(false);
  EXPECT_LT(o.first_seen_s, 0.0) << "saw its friend at " << o.first_seen_s << " s";
  EXPECT_GT(o.longest_spin_s, 20.0);
}

}  // namespace
}  // namespace formsim::eval
