#include "control/look_ahead.h"

#include <algorithm>
#include <cmath>

namespace formsim::control {

LookAheadBox look_ahead_box(const BodyGeometry& body, const ControllerDef& p, double tspeed,
                            double rspeed, double aheadbuffer_m) {
  // Bounding box of the commanded arc over the horizon, in B.
  const double front_m = body.chassis_center_B_m.x() + body.chassis_half_size_m.x();
  double x_max = 0.0, y_min = 0.0, y_max = 0.0;
  constexpr int kSteps = 10;
  for (int i = 1; i <= kSteps; ++i) {
    const double t = p.lookahead_horizon_s * i / kSteps;
    const double th = rspeed * t;
    const double x = std::abs(rspeed) > 1e-6 ? tspeed / rspeed * std::sin(th) : tspeed * t;
    const double y = std::abs(rspeed) > 1e-6 ? tspeed / rspeed * (1.0 - std::cos(th)) : 0.0;
    x_max = std::max(x_max, x);
    y_min = std::min(y_min, y);
    y_max = std::max(y_max, y);
  }
  const double half_w = body.chassis_half_size_m.y() + p.lookahead_side_margin_m;
  return {front_m, front_m + x_max + aheadbuffer_m, y_min - half_w, y_max + half_w};
}

LookAheadResult look_ahead(const BodyGeometry& body, const ControllerDef& p, const Observation& obs,
                           double tspeed, double rspeed, double aheadbuffer_m,
                           const std::optional<Vec2>& ignore_center_B, double ignore_radius_m,
                           const LookAheadWidening& widen) {
  LookAheadResult r{tspeed, rspeed};
  const std::size_t n = obs.laser_ranges_m.size();
  if (n < 2 || tspeed <= 0.0) return r;  // the look-ahead guards forward motion only

  const LookAheadBox band = look_ahead_box(body, p, tspeed, rspeed, aheadbuffer_m);
  const double box_x0 = band.x0_m, box_x1 = band.x1_m;
  const double box_y0 = band.y0_m - widen.right_m, box_y1 = band.y1_m + widen.left_m;

  const double step = obs.laser_fov_rad / static_cast<double>(n - 1);
  double best_prox = -1.0, best_y = 0.0;
  double free_left = 0.0, free_right = 0.0;
  double friend_prox = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = -obs.laser_fov_rad / 2 + step * static_cast<double>(i);
    const double range = obs.laser_ranges_m[i];
    (a > 0 ? free_left : free_right) += range;
    if (range >= obs.laser_range_max_m * 0.999) continue;
    const Vec2 pt = body.laser_mount_B_m + range * Vec2(std::cos(a), std::sin(a));
    if (pt.x() < box_x0 || pt.x() > box_x1 || pt.y() < box_y0 || pt.y() > box_y1) continue;
    const bool in_band = pt.y() >= band.y0_m && pt.y() <= band.y1_m;
    if (ignore_center_B && (pt - *ignore_center_B).norm() < ignore_radius_m) {
      // The friend: no obstacle, but closer than friend_clearance_m in our path it slows us.
      if (in_band && pt.x() < box_x0 + p.friend_clearance_m)
        friend_prox = std::max(friend_prox, 1.0 - (pt.x() - box_x0) / p.friend_clearance_m);
      continue;
    }
    if (!in_band && pt.x() < box_x0 + widen.from_m) continue;
    if (in_band) r.obstacle_in_path = true;
    const double prox = std::clamp(1.0 - (pt.x() - box_x0) / (box_x1 - box_x0), 0.0, 1.0);
    if (prox > best_prox) {
      best_prox = prox;
      best_y = pt.y();
    }
  }
  r.tspeed_m_s = tspeed * (1.0 - std::clamp(friend_prox, 0.0, 1.0));
  if (best_prox < 0.0) return r;
  r.obstacle = true;
  r.proximity = best_prox;
  // Turn away from the obstacle's side; dead ahead, toward the side with more free space.
  double away =
      best_y > 0.05 ? -1.0 : (best_y < -0.05 ? 1.0 : (free_left >= free_right ? 1.0 : -1.0));
  r.rspeed_rad_s = rspeed + away * p.k_avoid * best_prox;
  r.tspeed_m_s *= 1.0 - p.lookahead_slowdown * best_prox;
  return r;
}

}  // namespace formsim::control
