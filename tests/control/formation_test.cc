#include "control/formation.h"

#include <gtest/gtest.h>

#include "core/math.h"

namespace formsim::control {
namespace {

TEST(Formation, BuiltinsExist) {
  for (const char* name : {"line", "column", "diamond", "wedge", "circle"})
    EXPECT_TRUE(builtin_formation(name, 4).has_value()) << name;
  EXPECT_FALSE(builtin_formation("blob", 4).has_value());
}

TEST(Formation, CentredConductorIsMiddleId) {
  // Ids need not be consecutive: lessThanMe counts live ids.
  const auto f = *builtin_formation("line", 4);
  const auto slots = assign_chain(f, {2, 5, 7, 9});
  ASSERT_EQ(slots.size(), 4u);
  EXPECT_FALSE(slots[0].conductor);
  EXPECT_FALSE(slots[1].conductor);
  EXPECT_TRUE(slots[2].conductor);  // lessThanMe = floor(4/2) = 2 -> id 7
  EXPECT_EQ(slots[0].friend_id, 5);
  EXPECT_EQ(slots[1].friend_id, 7);
  EXPECT_EQ(slots[2].friend_id, -1);
  EXPECT_EQ(slots[3].friend_id, 7);
  EXPECT_NEAR(slots[0].camangle_rad, -kPi / 2, 1e-12);  // left cadre sees its friend to the right
  EXPECT_NEAR(slots[3].camangle_rad, kPi / 2, 1e-12);
}

TEST(Formation, ColumnConductorIsLowestId) {
  const auto slots = assign_chain(*builtin_formation("column", 3), {1, 2, 3});
  EXPECT_TRUE(slots[0].conductor);
  EXPECT_EQ(slots[1].friend_id, 1);
  EXPECT_EQ(slots[2].friend_id, 2);
  EXPECT_NEAR(slots[2].camangle_rad, 0.0, 1e-12);
}

TEST(Formation, DiamondSpotsForFour) {
  const double d = 0.7, s = d / std::sqrt(2.0);
  const auto slots = assign_chain(*builtin_formation("diamond", 4), {1, 2, 3, 4});
  const auto spots = desired_spots(slots, d);
  // Conductor 3 in front, 2 back-left, 4 back-right, 1 straight behind the conductor.
  EXPECT_NEAR(spots[2].x_m, 0.0, 1e-9);
  EXPECT_NEAR(spots[1].x_m, -s, 1e-9);
  EXPECT_NEAR(spots[1].y_m, s, 1e-9);
  EXPECT_NEAR(spots[3].x_m, -s, 1e-9);
  EXPECT_NEAR(spots[3].y_m, -s, 1e-9);
  EXPECT_NEAR(spots[0].x_m, -2 * s, 1e-9);
  EXPECT_NEAR(spots[0].y_m, 0.0, 1e-9);
}

TEST(Formation, CircleOfSixIsAHexagon) {
  const double d = 0.7;
  const auto slots = assign_chain(*builtin_formation("circle", 6), {1, 2, 3, 4, 5, 6});
  const auto spots = desired_spots(slots, d);
  // All robots on a circle of radius d (hexagon side = radius), centred behind the conductor.
  const double cx = -d, cy = 0.0;
  for (const auto& p : spots) EXPECT_NEAR(std::hypot(p.x_m - cx, p.y_m - cy), d, 1e-9);
}

}  // namespace
}  // namespace formsim::control
