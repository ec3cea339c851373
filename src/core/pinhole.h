#pragma once
// The pinhole camera model every module shares: the renderer rasterises with it, the oracle and
// ground truth project with it, the controller turns pixels into bearings with it.
// Camera frame C: x forward (optical axis), y left, z up (as sim::PhysicsWorld::X_W_C).
// Pixels: x right, y down, origin at the top-left corner of the top-left pixel, so pixel centres
// sit at +0.5.
#include <cmath>

#include "core/math.h"

namespace formsim {

struct Intrinsics {
  double fx_px = 0.0, fy_px = 0.0;  // focal lengths in pixels
  double cx_px = 0.0, cy_px = 0.0;  // principal point

  // Square pixels, principal point at the image centre, horizontal field of view hfov_rad.
  static Intrinsics from_hfov(int width_px, int height_px, double hfov_rad) {
    const double fx = (width_px / 2.0) / std::tan(hfov_rad / 2.0);
    return {fx, fx, width_px / 2.0, height_px / 2.0};
  }
};

// Pixel coordinates of p_C (p_C.x() > 0, in front of the camera).
inline Vec2 project_C(const Intrinsics& k, const Vec3& p_C) {
  return {k.cx_px - k.fx_px * (p_C.y() / p_C.x()), k.cy_px - k.fy_px * (p_C.z() / p_C.x())};
}

// Horizontal bearing (rad, CCW positive, about C's z) of the ray through image column u_px.
inline double bearing_of_column_rad(const Intrinsics& k, double u_px) {
  return std::atan((k.cx_px - u_px) / k.fx_px);
}

}  // namespace formsim
