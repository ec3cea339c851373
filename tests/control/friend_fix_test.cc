// The friend fix: the laser's range of a friend in full view, the marker's height's of one
// partly hidden, the bearing's sign.
#include "control/friend_fix.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_robot.h"

namespace formsim::control {
namespace {

using testing::friend_ahead;
using testing::pioneer_params;

TEST(FriendFix, LocatesFriendFromLaserAndBlob) {
  const ControllerParams p = pioneer_params();
  // Laser surface hit at 0.5 m straight ahead: friend's box centre is half a length further,
  // the B origin 4 cm ahead of the box centre (the marker axis comes from the float mesh).
  const auto fix = locate_friend(p.def, p.body, friend_ahead(p, 1, 0.5, 80.0), 1);
  ASSERT_TRUE(fix.has_value());
  EXPECT_TRUE(fix->from_laser);
  EXPECT_FALSE(fix->occluded);
  EXPECT_NEAR(fix->p_B_m.x(), 0.16 + 0.5 + 0.22 + 0.04, 1e-6);
  EXPECT_NEAR(fix->p_B_m.y(), 0.0, 1e-9);
}

// A friend 1.5 m ahead (laser range) with the left 60 % of its marker hidden behind something
// the laser sees 0.6 m ahead: the laser's 0.6 m is the occluder's, not the friend's. The fix
// says so, and puts the friend on the camera ray between the occluder and the width's range,
// where the marker's height (whole) says it is.
TEST(FriendFix, APartlyHiddenFriendIsRangedByItsMarkersHeightNotTheOccluder) {
  ControllerParams p = pioneer_params();
  const Observation clear = friend_ahead(p, 1, 1.5, 80.0);
  const double true_x = 0.16 + 1.5 + 0.22 + 0.04;
  const auto clear_fix = locate_friend(p.def, p.body, clear, 1);
  ASSERT_TRUE(clear_fix.has_value());
  ASSERT_TRUE(clear_fix->from_laser);
  EXPECT_NEAR(clear_fix->p_B_m.x(), true_x, p.def.friend_refine_step_m);

  Observation hidden = clear;
  Blob& b = hidden.blobs[0];
  b.left_px = b.right_px - static_cast<int>(std::lround(0.4 * (b.right_px - b.left_px)));
  b.cx_px = 0.5 * (b.left_px + b.right_px);
  for (int i = 80; i <= 100; ++i) hidden.laser_ranges_m[static_cast<std::size_t>(i)] = 0.6;
  const auto fix = locate_friend(p.def, p.body, hidden, 1);
  ASSERT_TRUE(fix.has_value());
  EXPECT_TRUE(fix->occluded);
  EXPECT_FALSE(fix->from_laser);
  // Beyond the occluder (0.6 m from the laser), no further than the friend really is by more
  // than the height's pixel and a half allows, and the truth within the interval.
  EXPECT_GT(fix->near_p_B_m.x(), 0.16 + 0.6 + 0.3);
  EXPECT_LE(fix->near_p_B_m.x(), true_x + 0.02);
  EXPECT_GE(fix->p_B_m.x(), true_x - 0.02);
  EXPECT_LT(fix->p_B_m.x() - fix->near_p_B_m.x(), 0.4);
  EXPECT_LT(fix->p_B_m.y(), 0.0);  // the visible part is right of the axis

  // The marker cut by the top of the image: its height says nothing, the interval reaches out
  // to the width's range.
  Observation cut = hidden;
  cut.blobs[0].top_px = 0;
  const auto cut_fix = locate_friend(p.def, p.body, cut, 1);
  ASSERT_TRUE(cut_fix.has_value());
  EXPECT_TRUE(cut_fix->occluded);
  EXPECT_GT(cut_fix->p_B_m.x(), true_x + 0.5);  // the width's range, too long by the hidden part

  // A blob without width (only a detector plugin reports one) that the laser's range does not
  // explain gives no fix, rather than an infinite range.
  Observation thin = hidden;
  thin.blobs[0].right_px = thin.blobs[0].left_px;
  EXPECT_FALSE(locate_friend(p.def, p.body, thin, 1).has_value());

  // A marker as narrow, but cut by the image border, is not taken for a hidden one: the laser's
  // range stands. One pixel inside the border the same marker is.
  Observation border = hidden;
  for (int i = 50; i <= 130; ++i) border.laser_ranges_m[static_cast<std::size_t>(i)] = 0.6;
  const int w = border.blobs[0].right_px - border.blobs[0].left_px;
  for (const int right : {160, 159}) {
    border.blobs[0].right_px = right;
    border.blobs[0].left_px = right - w;
    border.blobs[0].cx_px = right - 0.5 * w;
    const auto border_fix = locate_friend(p.def, p.body, border, 1);
    ASSERT_TRUE(border_fix.has_value());
    EXPECT_EQ(border_fix->occluded, right == 159) << right;
    EXPECT_EQ(border_fix->from_laser, right == 160) << right;
  }

  // Turned off: the laser's range, as before.
  p.def.friend_occluded_width_frac = 0.0;
  const auto off = locate_friend(p.def, p.body, hidden, 1);
  ASSERT_TRUE(off.has_value());
  EXPECT_TRUE(off->from_laser);
  EXPECT_FALSE(off->occluded);
  EXPECT_LT(off->p_B_m.x(), 0.16 + 0.6 + 0.5);
}

TEST(FriendFix, BlobLeftOfCentreIsPositiveBearing) {
  const ControllerParams p = pioneer_params();
  const auto fix = locate_friend(p.def, p.body, friend_ahead(p, 1, 0.5, 40.0), 1);
  ASSERT_TRUE(fix.has_value());
  EXPECT_GT(fix->p_B_m.y(), 0.0);
}

}  // namespace
}  // namespace formsim::control
