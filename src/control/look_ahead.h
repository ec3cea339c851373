#pragma once
// The paper's look-ahead sub-behaviour: the bounding box of the motion that (tspeed, rspeed)
// would produce over a short horizon, widened by the robot's size on the sides and by the
// aheadbuffer in front; laser points inside it push tspeed and rspeed away, in proportion to
// their proximity.
#include <optional>

#include "control/observation.h"
#include "core/body_geometry.h"
#include "core/controller_def.h"
#include "core/math.h"

namespace formsim::control {

// How far beyond the robot's own sides the box reaches: a conductor widens it by the
// formation's extent to its left and right, so that it steers the whole formation clear.
struct LookAheadWidening {
  double left_m = 0.0;
  double right_m = 0.0;
  // Only beyond this far ahead of the front: robots of the formation forming up beside the
  // conductor are not obstacles to steer the formation around (controller's
  // lookahead_widening_from_m; without widening it does not matter).
  double from_m = 0.0;
};

struct LookAheadResult {
  double tspeed_m_s;
  double rspeed_rad_s;
  bool obstacle = false;          // something was in the box
  bool obstacle_in_path = false;  // ... in the robot's own band (the box without widening)
  double proximity =
      0.0;  // of the nearest point in the box: 1 at the robot's front, 0 at the far end
};

// The box the look-ahead searches before any widening, in B (x forward, y left): from the
// chassis front to the far end of the commanded arc over the horizon plus the aheadbuffer, and
// the arc's sideways extent plus half the chassis width and the side margin on each side.
struct LookAheadBox {
  double x0_m = 0.0, x1_m = 0.0;
  double y0_m = 0.0, y1_m = 0.0;
};
LookAheadBox look_ahead_box(const BodyGeometry& body, const ControllerDef& p, double tspeed_m_s,
                            double rspeed_rad_s, double aheadbuffer_m);

// `ignore_center_B` (with ignore_radius_m): laser points there are not obstacles (the friend,
// which the robot is tracking and must be allowed to approach); in the path closer than
// p.friend_clearance_m to the front they slow it down, to a stop at the front.
LookAheadResult look_ahead(const BodyGeometry& body, const ControllerDef& p, const Observation& obs,
                           double tspeed_m_s, double rspeed_rad_s, double aheadbuffer_m,
                           const std::optional<Vec2>& ignore_center_B, double ignore_radius_m,
                           const LookAheadWidening& widen = {});

}  // namespace formsim::control
