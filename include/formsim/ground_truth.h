#pragma once
// What the simulation knows and a controller must not: a robot's true pose in the world frame W
// (x east, y north, z up, metres) and its true place in the formation. For scoring and plots.
#include "formsim/pose2.h"

namespace formsim {

struct GroundTruth {
  int id = 0;
  bool alive = false;    // false once removed by an event
  Pose2 pose_W;          // B in W
  double pan_rad = 0.0;  // true pan angle (the encoder may differ)
  double speed_m_s = 0.0;
  // The robot's place in the formation by ground truth (the chain the robots should converge to).
  bool conductor = false;
  int friend_id = -1;
};

}  // namespace formsim
