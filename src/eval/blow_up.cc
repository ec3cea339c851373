#include "eval/blow_up.h"

#include <cmath>
#include <cstdio>

namespace formsim::eval {
namespace {

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

BlowUpLimits blow_up_limits(const model::World& world) {
  const auto& p = world.physics;
  BlowUpLimits l;
  l.half_extent_m = 0.5 * world.floor.size_m + Vec2::Constant(p.world_bound_m);
  l.tilt_rad = p.tip_limit_rad;
  l.speed_m_s = p.speed_limit_factor * world.robot.max_speed_m_s;
  l.yaw_rate_rad_s = p.speed_limit_factor * world.robot.max_rspeed_rad_s;
  return l;
}

std::optional<std::string> blow_up_reason(const BodyState& b, const BlowUpLimits& l, double t_s) {
  const std::string who = "blow-up: robot " + std::to_string(b.id) + " ";
  const std::string when = " at t=" + fixed(t_s, 2) + " s";
  // Written so that a nan fails each test too.
  if (!(std::fabs(b.position_W_m.x()) <= l.half_extent_m.x() &&
        std::fabs(b.position_W_m.y()) <= l.half_extent_m.y()))
    return who + "left the world bounds (x=" + fixed(b.position_W_m.x(), 2) +
           " m, y=" + fixed(b.position_W_m.y(), 2) + " m; bounds +-" +
           fixed(l.half_extent_m.x(), 2) + " x +-" + fixed(l.half_extent_m.y(), 2) +
           " m: the floor plus physics.world_bound_m)" + when;
  if (!(b.tilt_rad <= l.tilt_rad))
    return who + "tipped over (tilt " + fixed(rad_to_deg(b.tilt_rad), 1) +
           " deg > physics.tip_limit_deg " + fixed(rad_to_deg(l.tilt_rad), 1) + ")" + when;
  if (!(b.speed_m_s <= l.speed_m_s))
    return who + "moved at " + fixed(b.speed_m_s, 2) + " m/s (> " + fixed(l.speed_m_s, 2) +
           " m/s: physics.speed_limit_factor x limits.max_speed_m_s)" + when;
  if (!(std::fabs(b.yaw_rate_rad_s) <= l.yaw_rate_rad_s))
    return who + "turned at " + fixed(rad_to_deg(b.yaw_rate_rad_s), 1) + " deg/s (> " +
           fixed(rad_to_deg(l.yaw_rate_rad_s), 1) +
           " deg/s: physics.speed_limit_factor x limits.max_rspeed_deg_s)" + when;
  return std::nullopt;
}

}  // namespace formsim::eval
