#include "model/robot_model.h"

#include <algorithm>

namespace formsim::model {

double drive_accel_limit_m_s2(const RobotModel& r) {
  const double d = -r.chassis_center_B_m.x();
  const double h = r.chassis_center_B_m.z();
  return d > 0.0 && h > 0.0 ? 0.5 * kGravity_m_s2 * d / h : 0.0;
}

BodyGeometry body_geometry(const RobotModel& r) {
  BodyGeometry b;
  b.drive_accel_limit_m_s2 = drive_accel_limit_m_s2(r);
  b.camera_mount_B_m = r.camera_mount_B_m.head<2>();
  b.laser_mount_B_m = r.laser_mount_B_m.head<2>();
  b.marker_B_m = r.marker_center_B_m.head<2>();
  b.chassis_center_B_m = r.chassis_center_B_m.head<2>();
  b.chassis_half_size_m = 0.5 * r.chassis_size_m.head<2>();
  b.marker_radius_m = r.marker_radius_m;
  const double marker_centre_above_camera_m = r.marker_center_B_m.z() - r.camera_mount_B_m.z();
  b.marker_bottom_above_camera_m = marker_centre_above_camera_m - 0.5 * r.marker_height_m;
  b.marker_top_above_camera_m = marker_centre_above_camera_m + 0.5 * r.marker_height_m;
  b.robot_size_m = std::max(r.chassis_size_m.x(), r.chassis_size_m.y());
  b.sonar_yaw_rad.clear();
  for (const auto& s : r.sonars) b.sonar_yaw_rad.push_back(s.yaw_rad);
  return b;
}

}  // namespace formsim::model
