#pragma once
// What a robot's controller sees in one control tick: its own sensors, odometry and radio, never
// its world pose. Filled by the trial runner from the simulated sensors.
#include <vector>

#include "core/blob.h"
#include "core/pose2.h"

namespace formsim::control {

struct CameraIntrinsics {
  double fx_px = 0.0;  // focal length in pixels (square pixels)
  double cx_px = 0.0;  // principal point, x right
  int width_px = 0;
};

struct Observation {
  double t_s = 0.0;
  bool camera_fresh = false;  // a new frame was processed this tick
  std::vector<Blob> blobs;    // blobs of the colours the controller asked for, sorted by color_id
  CameraIntrinsics camera;
  double pan_rad = 0.0;  // PTZ encoder, relative to the body x axis, CCW positive

  std::vector<double> laser_ranges_m;  // first beam at -laser_fov/2 (right)
  double laser_fov_rad = 0.0;
  double laser_range_max_m = 0.0;

  Pose2 odometry;  // own pose in the odometry frame (wheel encoders; starts at the origin)
};

// The controller's output for one tick.
struct Command {
  double tspeed_m_s = 0.0;
  double rspeed_rad_s = 0.0;
  double pan_target_rad = 0.0;
  std::vector<int> watch_ids;  // marker colours to look for in the next frame (the friend)
};

}  // namespace formsim::control
