#pragma once
// Eigen aliases shared by every module, and the angle helpers (formsim/angles.h, public).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "formsim/angles.h"

namespace formsim {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec3f = Eigen::Vector3f;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat4f = Eigen::Matrix4f;
using Isometry3 = Eigen::Isometry3d;

// The unit vector at angle_rad, CCW from the x axis.
inline Vec2 heading_vector(double angle_rad) { return {std::cos(angle_rad), std::sin(angle_rad)}; }

}  // namespace formsim
