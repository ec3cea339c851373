// What the laser and sonar show around the body: the cone, the corridor ahead, the free heading.
#include "control/range_view.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_robot.h"

namespace formsim::control {
namespace {

using testing::pioneer_params;

// A 181-beam, 180 deg laser that sees nothing but a hit `along_m` ahead of the laser on the beam
// at beam_deg (CCW positive).
Observation one_hit(int beam_deg, double along_m) {
  Observation o;
  o.laser_fov_rad = kPi;
  o.laser_range_max_m = 8.0;
  o.laser_ranges_m.assign(181, 8.0);
  o.laser_ranges_m[static_cast<std::size_t>(90 + beam_deg)] =
      along_m / std::cos(deg_to_rad(beam_deg));
  return o;
}

// The corridor counts a hit by its distance along the heading while it lies within the
// chassis' width plus the margin; the cone counts it by its range within its half angle.
TEST(RangeView, TheCorridorAheadIsTheChassisWidthPlusTheMargin) {
  const ControllerParams p = pioneer_params();
  const double half_width_m = p.body.chassis_half_size_m.y();  // the Pioneer's B is centred in y
  const double along_m = 0.3;
  for (int deg : {-60, -30, 0, 15, 45, 60}) {
    const Observation o = one_hit(deg, along_m);
    const double side_m = along_m * std::tan(deg_to_rad(std::abs(deg)));
    const double corridor = laser_min_in_corridor(p, o, 0.03);
    if (side_m <= half_width_m + 0.03)
      EXPECT_NEAR(corridor, along_m, 1e-9) << deg;
    else
      EXPECT_EQ(corridor, o.laser_range_max_m) << deg;
    const double cone = laser_min_in(o, 0.0, deg_to_rad(20.0));
    if (std::abs(deg) <= 20)
      EXPECT_NEAR(cone, along_m / std::cos(deg_to_rad(deg)), 1e-9) << deg;
    else
      EXPECT_EQ(cone, o.laser_range_max_m) << deg;
  }
  // A wider margin takes in the hit at 45 deg (0.3 m to the side): 0.19 + 0.12 > 0.3.
  EXPECT_NEAR(laser_min_in_corridor(p, one_hit(45, along_m), 0.12), along_m, 1e-9);
  // Without a laser, nothing is seen.
  EXPECT_TRUE(std::isinf(laser_min_in_corridor(p, Observation{}, 0.03)));
}

// A laser hit on beam beam_deg at range_m, the rest seeing nothing.
Observation one_hit_at_range(int beam_deg, double range_m) {
  Observation o = one_hit(beam_deg, 1.0);
  o.laser_ranges_m[static_cast<std::size_t>(90 + beam_deg)] = range_m;
  return o;
}

// A hit 2 cm ahead of the left half of the front face (the laser at (0.16, 0) in B): turning
// right in place swings that half of the face forward into it; turning left or backing off does
// not close on it; driving forward does. The Pioneer's front face is at
// x = 0.18 m.
TEST(RangeView, AnArcIsClearUnlessItClosesOnAHitWithinTheMargin) {
  const ControllerParams p = pioneer_params();
  const double front_m = p.body.chassis_center_B_m.x() + p.body.chassis_half_size_m.x();
  ASSERT_NEAR(front_m, 0.18, 1e-12);
  // (0.20, 0.10) in B: 0.04 ahead and 0.10 left of the laser, beam 68 deg.
  const Observation o = one_hit_at_range(68, std::hypot(0.04, 0.10));
  const double t = 0.1, w = deg_to_rad(44.0), margin = 0.04;
  EXPECT_FALSE(laser_arc_clear(p, o, 0.0, -w, t, margin));  // right: the left half comes forward
  EXPECT_TRUE(laser_arc_clear(p, o, 0.0, w, t, margin));    // left: it goes back
  EXPECT_FALSE(laser_arc_clear(p, o, 0.3, 0.0, t, margin));
  EXPECT_TRUE(laser_arc_clear(p, o, -0.3, 0.0, t, margin));
  // A tenth of a second at 44 deg/s brings the face 8 mm nearer: 1.2 cm off, outside 1 cm.
  EXPECT_TRUE(laser_arc_clear(p, o, 0.0, -w, t, 0.01));
  EXPECT_TRUE(laser_arc_clear(p, o, 0.0, 0.0, t, margin));  // no motion
  // A shorter turn right (0.05 rad) ends 1.5 cm off: 2 cm - 0.10 m x 0.05.
  EXPECT_TRUE(laser_arc_clear(p, o, 0.0, -0.5, t, 0.012));
  EXPECT_FALSE(laser_arc_clear(p, o, 0.0, -0.5, t, 0.018));
  // The mirror image: a hit ahead of the right half stops a turn left only.
  const Observation mirror = one_hit_at_range(-68, std::hypot(0.04, 0.10));
  EXPECT_FALSE(laser_arc_clear(p, mirror, 0.0, w, t, margin));
  EXPECT_TRUE(laser_arc_clear(p, mirror, 0.0, -w, t, margin));
  // Without a laser, nothing is in the way.
  EXPECT_TRUE(laser_arc_clear(p, Observation{}, 0.0, -w, t, margin));
}

// A wall 4 cm off the right side, from beside the laser to far ahead: turning away from it or
// driving along it is clear; turning into it is not.
TEST(RangeView, AWallBesideLetsTheRobotDriveAlongAndTurnAway) {
  const ControllerParams p = pioneer_params();
  const double side_m = p.body.chassis_half_size_m.y() + 0.04;
  Observation o = one_hit(0, 1.0);
  for (int deg = -90; deg <= 90; ++deg)
    o.laser_ranges_m[static_cast<std::size_t>(90 + deg)] =
        deg < -5 ? side_m / std::sin(deg_to_rad(-deg)) : 8.0;
  const double t = 0.1, w = deg_to_rad(44.0);
  EXPECT_TRUE(laser_arc_clear(p, o, 0.3, 0.0, t, 0.03));
  EXPECT_TRUE(laser_arc_clear(p, o, 0.3, w, t, 0.03));
  EXPECT_TRUE(laser_arc_clear(p, o, 0.0, w, t, 0.03));
  EXPECT_FALSE(laser_arc_clear(p, o, 0.0, -w, t, 0.05));
}

// A wall 1 m ahead across the whole view but for a gap far left: the free heading nearest
// straight ahead is the gap's; a heading outside the view comes back as it is.
TEST(RangeView, TheFreeHeadingNearestTheWantedOne) {
  const ControllerParams p = pioneer_params();
  Observation o = one_hit(0, 1.0);
  for (int deg = -90; deg <= 90; ++deg)
    o.laser_ranges_m[static_cast<std::size_t>(90 + deg)] = deg >= 60 ? 8.0 : 1.0;
  const auto dir = free_direction_toward(p, o, 0.0, 2.0);
  ASSERT_TRUE(dir.has_value());
  EXPECT_GT(*dir, deg_to_rad(60.0));
  EXPECT_DOUBLE_EQ(*free_direction_toward(p, o, deg_to_rad(120.0), 2.0), deg_to_rad(120.0));
  for (double& r : o.laser_ranges_m) r = 0.5;
  EXPECT_FALSE(free_direction_toward(p, o, 0.0, 2.0).has_value());
}

// The same wall with gaps far left and far right: the left one is nearer straight ahead, but
// with a preference for the right and a tie angle that takes the right gap in, the right one's
// heading nearest the preference is taken; with no tie angle the nearest still is.
TEST(RangeView, AFreeHeadingAboutAsNearGoesTheWayPreferred) {
  const ControllerParams p = pioneer_params();
  Observation o = one_hit(0, 1.0);
  for (int deg = -90; deg <= 90; ++deg)
    o.laser_ranges_m[static_cast<std::size_t>(90 + deg)] = (deg >= 60 || deg <= -70) ? 8.0 : 1.0;
  const auto nearest = free_direction_toward(p, o, 0.0, 2.0);
  ASSERT_TRUE(nearest.has_value());
  EXPECT_GT(*nearest, 0.0);
  const auto untied = free_direction_toward(p, o, 0.0, 2.0, std::nullopt, deg_to_rad(-85.0), 0.0);
  EXPECT_EQ(untied, nearest);
  const auto tied =
      free_direction_toward(p, o, 0.0, 2.0, std::nullopt, deg_to_rad(-85.0), deg_to_rad(40.0));
  ASSERT_TRUE(tied.has_value());
  EXPECT_NEAR(*tied, deg_to_rad(-85.0), 1e-9);
}

}  // namespace
}  // namespace formsim::control
