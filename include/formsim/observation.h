#pragma once
// What a robot's controller sees at one control tick: its own sensors, odometry and radio, never
// its world pose (that is ground_truth.h, for scoring). Frames: B is the robot body (x forward,
// y left, z up, origin between the wheels on the floor); C the camera (x along the optical axis,
// y left, z up); the odometry frame is where the robot's wheel odometry started. Angles CCW
// positive, radians; distances metres; times seconds of simulated time.
#include <optional>
#include <string>
#include <vector>

#include "formsim/blob.h"
#include "formsim/image_view.h"
#include "formsim/pose2.h"
#include "formsim/radio.h"
#include "formsim/robot_geometry.h"

namespace formsim {

// The pinhole model the camera's frames are rendered with. With the world's lens distortion on
// (camera.effects), the delivered frames are distorted away from it, as a real lens would.
// Pixels: x right, y down, origin at the top-left corner; the bearing of column u is
// atan((cx_px - u) / fx_px).
struct CameraIntrinsics {
  double fx_px = 0.0;  // focal length in pixels (square pixels)
  double cx_px = 0.0;  // principal point, x right
  int width_px = 0;
  double fy_px = 0.0;
  double cy_px = 0.0;  // principal point, y down
  int height_px = 0;
};

// Orders from outside the formation (scheduled events), heard by every robot; only a robot that
// is the conductor acts on them.
struct OperatorOrders {
  std::optional<std::string> switch_to;
  std::optional<double> conductor_speed_m_s;
};

struct Observation {
  double t_s = 0.0;
  int robot_id = 0;
  bool camera_fresh = false;  // a new frame was delivered since the last control tick
  // Blobs of the colours the controller asked for (Command::watch_ids) in the latest delivered
  // frame, found by the robot's detector (or the world's oracle), sorted by color_id.
  std::vector<Blob> blobs;
  CameraIntrinsics camera;
  // The latest delivered frame, after the camera model (noise, blur, lens, drops, latency):
  // the pixels the detector saw. Empty before the first delivered frame.
  ImageView image;
  double image_t_s = -1.0;  // when that frame was captured (earlier than t_s with latency)
  double pan_rad = 0.0;     // pan encoder, C's x axis relative to B's, CCW positive

  std::vector<double> laser_ranges_m;  // B's xy plane, first beam at -laser_fov_rad/2 (right)
  double laser_fov_rad = 0.0;
  double laser_range_max_m = 0.0;

  std::vector<double> sonar_ranges_m;  // one per transducer, in the robot model's order

  Pose2 odometry;  // own pose in the odometry frame (wheel encoders; starts at the origin)

  Inbox inbox;  // radio messages delivered at this tick
  OperatorOrders orders;

  RobotGeometry geometry;  // the robot's own model (the same every tick)
};

}  // namespace formsim
