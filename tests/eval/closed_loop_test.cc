// The closed loop with real rendering: a follower that starts 1.5 m from its friend with a random
// heading (+-60 deg) reaches the desired 0.7 m (+-10 %) at the camangle (+-5 deg) within 30
// simulated seconds while the friend drives straight, and is still there at the end.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "eval/trial.h"
#include "test_world.h"

namespace formsim::eval {
namespace {

struct Geometry {
  double distance_m, bearing_rad;
};

// Friend (robot index 0) as seen from the follower (index 1): true distance and bearing.
// The bearing is measured in the friend's heading frame (the formation's, as Definition 1 judges
// positions), so that the follower's own heading wobble does not count.
Geometry truth(const Trial& t) {
  const Pose2 follower = t.physics().robot_pose_W(1);
  const Pose2 leader = t.physics().robot_pose_W(0);
  const Vec2 rel = Pose2{follower.x_m, follower.y_m, leader.yaw_rad}.to_local(leader.position());
  return {rel.norm(), std::atan2(rel.y(), rel.x())};
}

class FollowerReachesCamangle : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(FollowerReachesCamangle, WithinThirtySeconds) {
  const double camangle_deg = std::get<0>(GetParam());
  const std::uint64_t seed = static_cast<std::uint64_t>(std::get<1>(GetParam()));
  const double a = deg_to_rad(camangle_deg);
  // The friend starts at (-4, 0); the follower 1.5 m away on the camangle ray.
  const double x = -4.0 - 1.5 * std::cos(a), y = -1.5 * std::sin(a);
  const model::World world = testing::load_project_world(
      "worlds/follow-n2.yaml",
      {"formation.custom.0.right_camangles_deg.0=" + std::to_string(camangle_deg),
       "robots.list.1.pose.x=" + std::to_string(x), "robots.list.1.pose.y=" + std::to_string(y),
       "duration.max_sim_s=30", "duration.conductor_travel_m=100"});
  TrialConfig cfg;
  cfg.seed = seed;
  Trial trial(world, cfg, testing::gl_context());
  const double d = world.formation.d_desired_m;
  auto in_place = [&](const Geometry& g) {
    return std::abs(g.distance_m - d) < 0.10 * d &&
           std::abs(rad_to_deg(wrap_angle_rad(g.bearing_rad - a))) < 5.0;
  };
  double reached_s = -1;
  while (!trial.done()) {
    trial.tick();
    if (reached_s < 0 && in_place(truth(trial))) reached_s = trial.time_s();
  }
  ASSERT_FALSE(trial.failed());
  const Geometry end = truth(trial);
  EXPECT_GE(reached_s, 0.0) << "never in place; at the end distance " << end.distance_m
                            << " m, bearing " << rad_to_deg(end.bearing_rad) << " deg";
  EXPECT_LE(reached_s, 30.0);
  EXPECT_TRUE(in_place(end)) << "lost its place: distance " << end.distance_m << " m, bearing "
                             << rad_to_deg(end.bearing_rad) << " deg";
  // The follower knows it is following: its controller sees the friend at the end.
  EXPECT_TRUE(testing::fm_state(trial.robots()[1]).friend_seen);
}

INSTANTIATE_TEST_SUITE_P(Camangles, FollowerReachesCamangle,
                         ::testing::Combine(::testing::Values(0, 45, -45, 90, -90),
                                            ::testing::Values(1, 2, 3)),
                         [](const auto& p) {
                           const int a = std::get<0>(p.param);
                           return std::string(a < 0 ? "minus" : "plus") +
                                  std::to_string(std::abs(a)) + "deg_seed" +
                                  std::to_string(std::get<1>(p.param));
                         });

}  // namespace
}  // namespace formsim::eval
