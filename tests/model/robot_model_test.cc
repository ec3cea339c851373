#include "model/robot_model.h"

#include <gtest/gtest.h>

namespace formsim::model {
namespace {

TEST(BodyGeometry, ProjectsTheRobotModelIntoTheFloorPlane) {
  RobotModel r;
  r.chassis_size_m = {0.5, 0.6, 0.2};
  r.chassis_center_B_m = {-0.1, 0.02, 0.14};
  r.camera_mount_B_m = {0.2, 0.01, 0.4};
  r.laser_mount_B_m = {0.25, -0.01, 0.17};
  r.marker_center_B_m = {-0.05, 0.0, 0.6};
  r.marker_radius_m = 0.07;
  r.marker_height_m = 0.1;
  r.sonars = {{{0.1, 0.2, 0.18}, 1.5}, {{0.1, -0.2, 0.18}, -1.5}};
  const BodyGeometry b = body_geometry(r);
  EXPECT_EQ(b.camera_mount_B_m, Vec2(0.2, 0.01));
  EXPECT_EQ(b.laser_mount_B_m, Vec2(0.25, -0.01));
  EXPECT_EQ(b.marker_B_m, Vec2(-0.05, 0.0));
  EXPECT_EQ(b.chassis_center_B_m, Vec2(-0.1, 0.02));
  EXPECT_EQ(b.chassis_half_size_m, Vec2(0.25, 0.3));
  EXPECT_EQ(b.marker_radius_m, 0.07);
  EXPECT_NEAR(b.marker_bottom_above_camera_m, 0.15, 1e-12);  // 0.6 - 0.05 - 0.4
  EXPECT_NEAR(b.marker_top_above_camera_m, 0.25, 1e-12);
  EXPECT_EQ(b.robot_size_m, 0.6);  // the larger chassis extent
  EXPECT_EQ(b.sonar_yaw_rad, (std::vector<double>{1.5, -1.5}));
}

}  // namespace
}  // namespace formsim::model
