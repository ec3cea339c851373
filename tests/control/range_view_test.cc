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
