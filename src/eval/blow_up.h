#pragma once
// Blow-up detection: a simulation can stay finite and still be nonsense (a 1e6 m wheel drove a
// robot 4 km in 0.8 s). After each control tick every live robot is checked against limits
// derived from the world (physics.world_bound_m, tip_limit_deg, speed_limit_factor and the
// robot's own speed limits); the first robot past one fails the trial with the reason.
#include <optional>
#include <string>

#include "core/math.h"
#include "model/world.h"

namespace formsim::eval {

// What the check needs of one robot's state (world frame).
struct BodyState {
  int id = 0;
  Vec2 position_W_m = Vec2::Zero();
  double tilt_rad = 0.0;  // angle of the body's z axis from the vertical
  double speed_m_s = 0.0;
  double yaw_rate_rad_s = 0.0;
};

struct BlowUpLimits {
  Vec2 half_extent_m = Vec2::Zero();  // |x|, |y| beyond these: out of the world
  double tilt_rad = 0.0;
  double speed_m_s = 0.0;
  double yaw_rate_rad_s = 0.0;
};

BlowUpLimits blow_up_limits(const model::World& world);

// "blow-up: robot 2 left the world bounds (x=4000.00 m, y=0.00 m; the floor's edge plus 100 m)
// at t=0.80 s", or nullopt when the robot is within every limit.
std::optional<std::string> blow_up_reason(const BodyState& body, const BlowUpLimits& limits,
                                          double t_s);

}  // namespace formsim::eval
