#include "control/range_view.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace formsim::control {
namespace {

// Beam i's hit in B, the laser at laser_B; nullopt for a beam that hit nothing (it reads the
// laser's range). The laser has at least two beams.
std::optional<Vec2> laser_hit_B(const Observation& obs, const Vec2& laser_B, std::size_t i) {
  const double range = obs.laser_ranges_m[i];
  if (range >= obs.laser_range_max_m * 0.999) return std::nullopt;
  const double step = obs.laser_fov_rad / static_cast<double>(obs.laser_ranges_m.size() - 1);
  return laser_B + range * heading_vector(-obs.laser_fov_rad / 2 + step * static_cast<double>(i));
}

}  // namespace

double laser_min_in(const Observation& obs, double a, double half_width) {
  const auto n = obs.laser_ranges_m.size();
  if (n < 2) return std::numeric_limits<double>::infinity();  // no laser: nothing seen
  const double step = obs.laser_fov_rad / static_cast<double>(n - 1);
  const double first = -obs.laser_fov_rad / 2;
  double best = obs.laser_range_max_m;
  for (std::size_t i = 0; i < n; ++i) {
    const double beam = first + step * static_cast<double>(i);
    if (std::abs(wrap_angle_rad(beam - a)) <= half_width)
      best = std::min(best, obs.laser_ranges_m[i]);
  }
  return best;
}

double laser_min_in_corridor(const ControllerParams& p, const Observation& obs, double margin_m) {
  const auto n = obs.laser_ranges_m.size();
  if (n < 2) return std::numeric_limits<double>::infinity();
  const Vec2& laser = p.body.laser_mount_B_m;
  const double half_width_m = p.body.chassis_half_size_m.y() + margin_m;
  double best = obs.laser_range_max_m;
  for (std::size_t i = 0; i < n; ++i) {
    const auto hit = laser_hit_B(obs, laser, i);
    if (hit && hit->x() > laser.x() &&
        std::abs(hit->y() - p.body.chassis_center_B_m.y()) <= half_width_m)
      best = std::min(best, hit->x() - laser.x());
  }
  return best;
}

bool laser_arc_clear(const ControllerParams& p, const Observation& obs, double tspeed_m_s,
                     double rspeed_rad_s, double duration_s, double margin_m) {
  const auto n = obs.laser_ranges_m.size();
  if (n < 2 || duration_s <= 0.0) return true;
  const Vec2& centre = p.body.chassis_center_B_m;
  const Vec2& half = p.body.chassis_half_size_m;
  // How far a point is outside the outline (0 inside).
  auto gap_m = [&](const Vec2& q) { return ((q - centre).cwiseAbs() - half).cwiseMax(0.0).norm(); };
  const double outline_reach_m = (centre.cwiseAbs() + half).norm();
  const double travel_m = std::abs(tspeed_m_s) * duration_s;
  const double turn_rad = std::abs(rspeed_rad_s) * duration_s;
  // Sampled so that no point of the outline moves more than 3 mm between samples.
  constexpr double kSampleM = 0.003;
  const int samples =
      std::max(1, static_cast<int>(std::ceil((travel_m + turn_rad * outline_reach_m) / kSampleM)));
  const double reach_m = outline_reach_m + margin_m + travel_m;
  // A range beyond this is a hit beyond reach_m of B (triangle inequality, and a nanometre for
  // rounding): no trigonometry.
  const double range_reach_m = reach_m + p.body.laser_mount_B_m.norm() + 1e-9;
  std::vector<Vec2> hits;
  for (std::size_t i = 0; i < n; ++i) {
    if (obs.laser_ranges_m[i] > range_reach_m) continue;
    const auto hit = laser_hit_B(obs, p.body.laser_mount_B_m, i);
    if (hit && hit->norm() <= reach_m) hits.push_back(*hit);
  }
  if (hits.empty()) return true;
  std::vector<double> gap0_m(hits.size());
  for (std::size_t j = 0; j < hits.size(); ++j) gap0_m[j] = gap_m(hits[j]);
  constexpr double kCloserM = 1e-4;  // a hit the motion moves along stays as close, to rounding
  for (int k = 1; k <= samples; ++k) {
    const double tau_s = duration_s * k / samples;
    const double yaw_rad = rspeed_rad_s * tau_s;
    // The body's pose after tau_s on its arc, in B at the start.
    const Vec2 at_m =
        std::abs(rspeed_rad_s) > 1e-9
            ? Vec2(std::sin(yaw_rad), 1.0 - std::cos(yaw_rad)) * (tspeed_m_s / rspeed_rad_s)
            : Vec2(tspeed_m_s * tau_s, 0.0);
    const Eigen::Rotation2Dd to_body(-yaw_rad);
    for (std::size_t j = 0; j < hits.size(); ++j) {
      const double gap = gap_m(to_body * (hits[j] - at_m));
      if (gap < margin_m && gap < gap0_m[j] - kCloserM) return false;
    }
  }
  return true;
}

bool sonar_echo_within(const ControllerParams& p, const Observation& obs, double yaw_rad) {
  for (std::size_t i = 0; i < obs.sonar_ranges_m.size() && i < p.body.sonar_yaw_rad.size(); ++i) {
    if (std::abs(wrap_angle_rad(p.body.sonar_yaw_rad[i] - yaw_rad)) <=
            p.def.sonar_stop_half_angle_rad &&
        obs.sonar_ranges_m[i] < p.def.sonar_stop_m)
      return true;
  }
  return false;
}

std::optional<double> free_direction_toward(const ControllerParams& p, const Observation& obs,
                                            double want_rad, double reach_m,
                                            const std::optional<Vec2>& ignore_B,
                                            std::optional<double> prefer_rad, double tie_rad) {
  const std::size_t n = obs.laser_ranges_m.size();
  if (n < 2 || std::abs(want_rad) > obs.laser_fov_rad / 2) return want_rad;
  std::vector<Vec2> points;  // laser hits in B
  for (std::size_t i = 0; i < n; ++i) {
    const auto q = laser_hit_B(obs, p.body.laser_mount_B_m, i);
    if (!q || (ignore_B && (*q - *ignore_B).norm() <
                               p.body.chassis_half_size_m.norm() + p.def.friend_ignore_margin_m))
      continue;
    points.push_back(*q);
  }
  const double half_width = p.body.chassis_half_size_m.y() + p.def.free_path_side_margin_m;
  std::optional<double> best;
  std::vector<double> frees;  // only with a preference: the tie-break's candidates
  for (double a = -obs.laser_fov_rad / 2; a <= obs.laser_fov_rad / 2 + 1e-9;
       a += p.def.free_direction_step_rad) {
    const Vec2 u = heading_vector(a);
    const bool free = std::none_of(points.begin(), points.end(), [&](const Vec2& q) {
      const double along = q.dot(u);
      return along > 0.0 && along < reach_m && std::abs(u.x() * q.y() - u.y() * q.x()) < half_width;
    });
    if (!free) continue;
    if (prefer_rad) frees.push_back(a);
    if (!best || std::abs(a - want_rad) < std::abs(*best - want_rad)) best = a;
  }
  if (best && prefer_rad) {
    const double near = std::abs(*best - want_rad) + tie_rad;
    for (double a : frees)
      if (std::abs(a - want_rad) <= near &&
          std::abs(a - *prefer_rad) < std::abs(*best - *prefer_rad))
        best = a;
  }
  return best;
}

}  // namespace formsim::control
