// Blow-up detection on its own: the limits a world implies and the reason of each kind.
#include "eval/blow_up.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace formsim::eval {
namespace {

BlowUpLimits pioneer_limits() {
  model::World w;  // floor 40 x 12 m, world_bound_m 100, tip 60 deg, factor 10
  w.robot.max_speed_m_s = 1.6;
  w.robot.max_rspeed_rad_s = deg_to_rad(300);
  return blow_up_limits(w);
}

TEST(BlowUp, LimitsComeFromTheWorld) {
  const BlowUpLimits l = pioneer_limits();
  EXPECT_EQ(l.half_extent_m, Vec2(120, 106));
  EXPECT_DOUBLE_EQ(l.tilt_rad, deg_to_rad(60));
  EXPECT_DOUBLE_EQ(l.speed_m_s, 16.0);
  EXPECT_DOUBLE_EQ(l.yaw_rate_rad_s, deg_to_rad(3000));
}

TEST(BlowUp, EachLimitHasItsReason) {
  const BlowUpLimits l = pioneer_limits();
  BodyState ok;
  ok.id = 2;
  ok.position_W_m = Vec2(119, -105);
  ok.tilt_rad = deg_to_rad(59);
  ok.speed_m_s = 15.9;
  ok.yaw_rate_rad_s = -deg_to_rad(2999);
  EXPECT_FALSE(blow_up_reason(ok, l, 1.0));

  BodyState far = ok;
  far.position_W_m = Vec2(4000, 0);
  EXPECT_EQ(blow_up_reason(far, l, 0.8).value_or(""),
            "blow-up: robot 2 left the world bounds (x=4000.00 m, y=0.00 m; bounds +-120.00 x "
            "+-106.00 m: the floor plus physics.world_bound_m) at t=0.80 s");
  BodyState tipped = ok;
  tipped.tilt_rad = deg_to_rad(90);
  EXPECT_NE(blow_up_reason(tipped, l, 1).value_or("").find("robot 2 tipped over (tilt 90.0 deg"),
            std::string::npos);
  BodyState fast = ok;
  fast.speed_m_s = 5000;
  EXPECT_NE(blow_up_reason(fast, l, 1).value_or("").find("robot 2 moved at 5000.00 m/s"),
            std::string::npos);
  BodyState spinning = ok;
  spinning.yaw_rate_rad_s = -100;
  EXPECT_NE(blow_up_reason(spinning, l, 1).value_or("").find("robot 2 turned at"),
            std::string::npos);
  BodyState nan = ok;  // a nan is past every limit
  nan.speed_m_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(blow_up_reason(nan, l, 1));
}

}  // namespace
}  // namespace formsim::eval
