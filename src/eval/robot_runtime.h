#pragma once
// Per-robot mutable state of a trial: the controller's state and output, and the latest reading
// of each of the robot's sensors (what the next control tick observes).
#include <vector>

#include "control/controller.h"
#include "control/telemetry.h"
#include "core/blob.h"
#include "core/pose2.h"

namespace formsim::eval {

struct RobotRuntime {
  int id = 0;
  bool alive = true;  // false once removed by an event
  control::ControllerState controller;
  control::Command command;
  // What the controller reports about itself (the harness reads this, never `controller`).
  control::ControllerTelemetry telemetry;
  Pose2 odometry;
  std::vector<Blob> blobs;         // what drives the controller (vision or oracle, per world)
  std::vector<Blob> vision_blobs;  // found in the latest camera frame's delivered pixels
  std::vector<Blob> oracle_blobs;  // the geometric oracle's, for the same targets
  bool camera_fresh = false;       // the latest frame was delivered (until a control tick used it)
  std::vector<double> laser_ranges_m;
  std::vector<double> sonar_ranges_m;
};

}  // namespace formsim::eval
