#pragma once
// Per-robot mutable state of a trial: the robot's controller and detector, the controller's
// output, and the latest reading of each of the robot's sensors (what the next control tick
// observes).
#include <memory>
#include <optional>
#include <vector>

#include "control/observation.h"
#include "control/telemetry.h"
#include "core/blob.h"
#include "core/image.h"
#include "core/math.h"
#include "core/pose2.h"
#include "formsim/controller.h"
#include "formsim/detector.h"

namespace formsim::eval {

struct RobotRuntime {
  int id = 0;
  bool alive = true;                                // false once removed by an event
  std::unique_ptr<formsim::Controller> controller;  // the built-in one unless replaced
  std::unique_ptr<formsim::Detector> detector;      // null: the camera pipeline's built-in one
  control::Command command;
  // What the controller reports about itself (the harness reads this, never `controller`).
  control::ControllerTelemetry telemetry;
  Pose2 odometry;
  std::vector<Blob> blobs;         // what drives the controller (vision or oracle, per world)
  std::vector<Blob> vision_blobs;  // found in the latest camera frame's delivered pixels
  std::vector<Blob> oracle_blobs;  // the geometric oracle's, for the same targets
  bool camera_fresh = false;       // the latest frame was delivered (until a control tick used it)
  // The latest delivered frame (after the camera model), shared with observations that hold it:
  // the camera writes its next frame elsewhere while someone else holds this one.
  std::shared_ptr<ImageRgba> camera_frame;
  double camera_frame_t_s = -1.0;  // when it was captured
  // Ground truth for the video, never observed by a controller: the true centroid (pixels) of
  // the friend's marker in camera_frame, the truth perception.csv judges vision's centroid by;
  // empty when the robot has no friend or the marker is behind the camera.
  std::optional<Vec2> friend_marker_truth_px;
  std::vector<double> laser_ranges_m;
  std::vector<double> sonar_ranges_m;
};

}  // namespace formsim::eval
