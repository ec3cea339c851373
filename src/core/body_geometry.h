#pragma once
// The few figures of the robot type a controller may know (all robots are the same model): where
// its sensors sit and the shape the laser sees on a friend. Positions in the body frame B.
// Derived from the robot model by model::body_geometry() and from nowhere else, so it has no
// defaults of its own (the robot file's are the only ones).
#include <vector>

#include "core/math.h"

namespace formsim {

struct BodyGeometry {
  Vec2 camera_mount_B_m = Vec2::Zero();
  Vec2 laser_mount_B_m = Vec2::Zero();
  Vec2 marker_B_m = Vec2::Zero();          // marker axis
  Vec2 chassis_center_B_m = Vec2::Zero();  // laser-height outline: an axis-aligned box
  Vec2 chassis_half_size_m = Vec2::Zero();
  double marker_radius_m = 0.0;
  // The marker's bottom and top edges above the camera's optical centre (negative: below it).
  // Its height in the image gives a range that a part hidden at its side does not change.
  double marker_bottom_above_camera_m = 0.0;
  double marker_top_above_camera_m = 0.0;
  double robot_size_m = 0.0;            // the paper's robot-size: the larger chassis extent
  double drive_accel_limit_m_s2 = 0.0;  // the drive's speed ramp (0: none)
  std::vector<double> sonar_yaw_rad;
};

}  // namespace formsim
