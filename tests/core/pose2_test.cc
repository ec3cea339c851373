#include "core/pose2.h"

#include <gtest/gtest.h>

namespace formsim {
namespace {

TEST(Pose2, ComposeInverseIsIdentity) {
  const Pose2 p{1.0, -2.0, 0.7};
  const Pose2 id = p.compose(p.inverse());
  EXPECT_NEAR(id.x_m, 0.0, 1e-12);
  EXPECT_NEAR(id.y_m, 0.0, 1e-12);
  EXPECT_NEAR(id.yaw_rad, 0.0, 1e-12);
}

TEST(Pose2, ToLocal) {
  const Pose2 p{1.0, 1.0, kPi / 2};
  const Vec2 l = p.to_local({1.0, 2.0});  // one metre ahead of a robot facing +y
  EXPECT_NEAR(l.x(), 1.0, 1e-12);
  EXPECT_NEAR(l.y(), 0.0, 1e-12);
}

TEST(Angles, WrapToHalfOpenPi) {
  EXPECT_NEAR(wrap_angle_rad(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(0.5), 0.5, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(-0.5 - 4 * kPi), -0.5, 1e-9);
}

}  // namespace
}  // namespace formsim
