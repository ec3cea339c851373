#pragma once
// The few figures of the robot type a controller may know (all robots are the same model): where
// its sensors sit and the shape the laser sees on a friend. Positions in the body frame B.
// Derived from the robot model by model::body_geometry(); the defaults are the Pioneer 2-DX's.
#include <vector>

#include "core/math.h"

namespace formsim {

struct BodyGeometry {
  Vec2 camera_mount_B_m{0.13, 0.0};
  Vec2 laser_mount_B_m{0.16, 0.0};
  Vec2 marker_B_m{-0.04, 0.0};          // marker axis
  Vec2 chassis_center_B_m{-0.04, 0.0};  // laser-height outline: an axis-aligned box
  Vec2 chassis_half_size_m{0.22, 0.19};
  double marker_radius_m = 0.05;
  double robot_size_m = 0.44;  // the paper's robot-size: the larger chassis extent
  std::vector<double> sonar_yaw_rad;
};

}  // namespace formsim
