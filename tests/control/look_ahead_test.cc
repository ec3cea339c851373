#include "control/look_ahead.h"

#include <gtest/gtest.h>

#include <cmath>

namespace formsim::control {
namespace {

BodyGeometry body() {
  BodyGeometry b;
  b.chassis_center_B_m = Vec2(0.0, 0.0);
  b.chassis_half_size_m = Vec2(0.2, 0.2);
  b.laser_mount_B_m = Vec2(0.2, 0.0);  // at the front
  return b;
}

// A scan with a short wall of points straight ahead, `gap_m` in front of the front.
Observation wall_ahead(double gap_m) {
  Observation o;
  o.laser_fov_rad = kPi;
  o.laser_range_max_m = 8.0;
  o.laser_ranges_m.assign(181, 8.0);
  for (int i = 88; i <= 92; ++i) {
    const double a = -kPi / 2 + kPi * i / 180.0;
    o.laser_ranges_m[static_cast<std::size_t>(i)] = gap_m / std::cos(a);
  }
  return o;
}

// The friend is not an obstacle, but with friend_clearance_m it slows the robot that comes
// closer than that to it, linearly to a stop at the front; off (0), it does not.
TEST(LookAhead, AFriendCloserThanTheClearanceSlowsTheRobot) {
  ControllerDef p;
  const BodyGeometry b = body();
  const Vec2 friend_B(0.2 + 0.05 + 0.2, 0.0);  // its centre: 5 cm in front of us, 0.4 m long
  const Observation o = wall_ahead(0.05);
  ASSERT_EQ(p.friend_clearance_m, 0.0);
  LookAheadResult r = look_ahead(b, p, o, 0.4, 0.0, 0.1, friend_B, 0.35);
  EXPECT_EQ(r.tspeed_m_s, 0.4);
  EXPECT_FALSE(r.obstacle);
  p.friend_clearance_m = 0.1;
  r = look_ahead(b, p, o, 0.4, 0.0, 0.1, friend_B, 0.35);
  EXPECT_NEAR(r.tspeed_m_s, 0.4 * 0.5, 1e-9);  // halfway into the clearance
  EXPECT_EQ(r.rspeed_rad_s, 0.0);              // slowed, not turned away
  EXPECT_FALSE(r.obstacle);
  // Farther than the clearance: as before.
  r = look_ahead(b, p, wall_ahead(0.15), 0.4, 0.0, 0.1, Vec2(0.2 + 0.15 + 0.2, 0.0), 0.35);
  EXPECT_EQ(r.tspeed_m_s, 0.4);
  // The same points when they are not the friend are an obstacle.
  r = look_ahead(b, p, o, 0.4, 0.0, 0.1, std::nullopt, 0.0);
  EXPECT_TRUE(r.obstacle);
  EXPECT_LT(r.tspeed_m_s, 0.4);
}

}  // namespace
}  // namespace formsim::control
