#pragma once
// What a robot knows of its own type (every robot of a world is the same model, so this is also
// the shape of its friend): where its sensors sit and the outline its laser sees on a robot, in
// the body frame B (x forward, y left; metres, radians). A laser range is measured from the laser
// mount; a follower behind its friend at heading 0 reads range = d - laser_mount_x_m -
// (chassis_half_length_m - chassis_center_x_m) for a B-origin distance d.
#include <vector>

namespace formsim {

struct RobotGeometry {
  double camera_mount_x_m = 0.0, camera_mount_y_m = 0.0;  // the pan axis
  double laser_mount_x_m = 0.0, laser_mount_y_m = 0.0;
  double marker_x_m = 0.0, marker_y_m = 0.0;  // the colour marker's axis
  double marker_radius_m = 0.0;
  // The chassis at laser height: a box centred here with these half extents.
  double chassis_center_x_m = 0.0, chassis_center_y_m = 0.0;
  double chassis_half_length_m = 0.0, chassis_half_width_m = 0.0;
  std::vector<double> sonar_yaw_rad;  // each transducer's direction, the order of the readings
};

}  // namespace formsim
