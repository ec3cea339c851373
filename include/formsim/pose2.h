#pragma once
// Planar pose of a body frame in a parent frame: position in metres, yaw in radians (CCW about +z).
#include <Eigen/Core>
#include <cmath>

#include "formsim/angles.h"

namespace formsim {

struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;

  Eigen::Vector2d position() const { return {x_m, y_m}; }

  // this * other: other is expressed in this pose's frame.
  Pose2 compose(const Pose2& other) const {
    const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
    return {x_m + c * other.x_m - s * other.y_m, y_m + s * other.x_m + c * other.y_m,
            wrap_angle_rad(yaw_rad + other.yaw_rad)};
  }

  Pose2 inverse() const {
    const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
    return {-c * x_m - s * y_m, s * x_m - c * y_m, wrap_angle_rad(-yaw_rad)};
  }

  // A parent-frame point expressed in this frame.
  Eigen::Vector2d to_local(const Eigen::Vector2d& p_parent) const {
    const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
    const Eigen::Vector2d d = p_parent - position();
    return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
  }
};

}  // namespace formsim
