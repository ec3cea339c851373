#pragma once
// What the controller's tests share: the Pioneer's parameters, a follower's state and a
// camera/laser view of a friend straight ahead.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include "control/controller.h"
#include "core/diagnostics.h"
#include "io/world_loader.h"
#include "model/robot_model.h"

namespace formsim::control::testing {

// The defaults of every section, on the Pioneer 2-DX of models/ (the body geometry has no
// defaults of its own).
inline ControllerParams pioneer_params() {
  Diagnostics diags;
  const auto robot =
      io::load_robot_model(FORMSIM_SOURCE_DIR "/models/pioneer2dx/pioneer2dx.yaml", diags);
  if (!robot) ADD_FAILURE() << diags.format_all();
  ControllerParams p;
  if (robot) p.body = model::body_geometry(*robot);
  return p;
}

// A follower (id 2) of robot 1, in a team of two, at camangle_rad.
inline ControllerState follower_of_robot_1(double camangle_rad = 0.0) {
  ControllerState s;
  s.know.slot = {2, false, 1, 1, camangle_rad};
  s.know.n = 2;
  return s;
}

// The image rows of the marker at range t_m straight ahead (camera to marker axis), its top and
// bottom rims at their nearer or farther points as the camera sees them; cy = 60, fy = 177.
inline std::pair<int, int> marker_rows(const ControllerParams& p, double t_m) {
  const double r = p.body.marker_radius_m, fy = 177.0;
  const double top = std::max(p.body.marker_top_above_camera_m / (t_m - r),
                              p.body.marker_top_above_camera_m / (t_m + r));
  const double bottom = std::min(p.body.marker_bottom_above_camera_m / (t_m - r),
                                 p.body.marker_bottom_above_camera_m / (t_m + r));
  return {static_cast<int>(std::lround(60.0 - fy * top)),
          static_cast<int>(std::lround(60.0 - fy * bottom))};
}

// A camera/laser observation of a friend straight ahead at `range_m` of laser range, its marker
// as wide and as tall as it is at that range (the Pioneer: laser 0.16 m ahead of B, the friend's
// marker axis 0.22 + 0.04 - 0.04 m behind its back, the camera 0.13 m ahead of B).
inline Observation friend_ahead(const ControllerParams& p, int friend_id, double laser_range_m,
                                double blob_cx_px) {
  const double t_m = laser_range_m + 0.16 + 0.22 - 0.13;
  Observation o;
  o.camera_fresh = true;
  o.camera = {177.0, 80.0, 160, 177.0, 60.0, 120};
  Blob b;
  b.color_id = friend_id;
  b.cx_px = blob_cx_px;
  b.cy_px = 60;
  b.area_px = 100;
  const auto half_px =
      static_cast<int>(std::lround(177.0 * std::tan(std::asin(p.body.marker_radius_m / t_m))));
  b.left_px = static_cast<int>(blob_cx_px) - half_px;
  b.right_px = static_cast<int>(blob_cx_px) + half_px;
  std::tie(b.top_px, b.bottom_px) = marker_rows(p, t_m);
  o.blobs = {b};
  o.laser_fov_rad = kPi;
  o.laser_range_max_m = 8.0;
  o.laser_ranges_m.assign(181, 8.0);
  for (int i = 85; i <= 95; ++i) o.laser_ranges_m[static_cast<std::size_t>(i)] = laser_range_m;
  return o;
}

}  // namespace formsim::control::testing
