#pragma once
// What a robot's controller sees in one control tick: its own sensors, odometry and radio, never
// its world pose. Filled by the trial runner from the simulated sensors.
#include <optional>
#include <string>
#include <vector>

#include "core/blob.h"
#include "core/pose2.h"

namespace formsim::control {

struct CameraIntrinsics {
  double fx_px = 0.0;  // focal length in pixels (square pixels)
  double cx_px = 0.0;  // principal point, x right
  int width_px = 0;
};

// Radio messages (the paper's two channels): heartbeats carry an id; the conductor's messages
// carry the current formation.
struct Heartbeat {
  int from_id = 0;
};
struct ConductorMessage {
  int from_id = 0;
  std::string formation;
};
struct Inbox {
  std::vector<Heartbeat> heartbeats;        // sorted by from_id
  std::vector<ConductorMessage> conductor;  // sorted by from_id
};
struct Outbox {
  bool heartbeat = false;
  std::optional<ConductorMessage> conductor;  // sent by a robot that believes it leads
};

// Orders from outside the formation (scheduled events), heard by every robot; only a robot that
// is the conductor acts on them.
struct OperatorOrders {
  std::optional<std::string> switch_to;
  std::optional<double> conductor_speed_m_s;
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

  std::vector<double> sonar_ranges_m;  // one per transducer, order of BodyGeometry::sonar_yaw_rad

  Pose2 odometry;  // own pose in the odometry frame (wheel encoders; starts at the origin)

  Inbox inbox;
  OperatorOrders orders;
};

// The controller's output for one tick.
struct Command {
  double tspeed_m_s = 0.0;
  double rspeed_rad_s = 0.0;
  double pan_target_rad = 0.0;
  std::optional<double> pan_rate_rad_s;  // set when the pan unit is in velocity mode
  std::vector<int> watch_ids;  // marker colours to look for in the next frame (the friend)
  Outbox outbox;
};

}  // namespace formsim::control
