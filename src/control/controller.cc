#include "control/controller.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace formsim::control {
namespace {

Vec2 unit(double a) { return {std::cos(a), std::sin(a)}; }

Vec2 rotate(const Vec2& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

const Blob* largest_blob(const Observation& obs, int id) {
  const Blob* best = nullptr;
  for (const auto& b : obs.blobs)
    if (b.color_id == id && (!best || b.area_px > best->area_px)) best = &b;
  return best;
}

// Minimum laser range over the beams within [a - half_width, a + half_width].
double laser_min_in(const Observation& obs, double a, double half_width) {
  const auto n = obs.laser_ranges_m.size();
  if (n < 2) return obs.laser_range_max_m;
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

Command conductor_step(const ControllerParams& p) {
  Command c;
  c.tspeed_m_s = p.conductor_speed_m_s;
  c.rspeed_rad_s = 0.0;
  c.pan_target_rad = 0.0;
  return c;
}

}  // namespace

std::optional<FriendFix> locate_friend(const ControllerParams& p, const Observation& obs,
                                       int friend_id) {
  const Blob* b = largest_blob(obs, friend_id);
  if (!b || obs.camera.fx_px <= 0.0) return std::nullopt;
  const double fx = obs.camera.fx_px;
  // Bearing of the marker axis from the camera's pan axis, in B (CCW positive: image x grows to
  // the right, so left of centre is a positive angle).
  const double bearing = obs.pan_rad + std::atan((obs.camera.cx_px - b->cx_px) / fx);
  const double half_width_rad = std::atan(0.5 * static_cast<double>(b->right_px - b->left_px) / fx);
  const Vec2& cam = p.body.camera_mount_B_m;
  const Vec2& las = p.body.laser_mount_B_m;

  // Range along the marker's bearing from the laser; the beam hits the friend's chassis, whose
  // outline is a box around its marker axis. Assume the friend shares our heading (true once in
  // formation) to convert the surface hit into the distance to its centre.
  const double r_laser = laser_min_in(obs, bearing, half_width_rad + deg_to_rad(2.0));
  Vec2 marker_B;
  bool from_laser = false;
  if (r_laser < obs.laser_range_max_m * 0.999) {
    const Vec2 u = unit(bearing);
    const Vec2 h = p.body.chassis_half_size_m;
    const double support =
        std::min(h.x() / std::max(std::abs(u.x()), 1e-6), h.y() / std::max(std::abs(u.y()), 1e-6));
    const Vec2 box_center = las + (r_laser + support) * u;
    marker_B = box_center + (p.body.marker_B_m - p.body.chassis_center_B_m);
    from_laser = true;
  } else {
    // Nothing in laser range along that bearing: use the marker's apparent width.
    if (half_width_rad <= 0.0) return std::nullopt;
    const double dist = p.body.marker_radius_m / std::sin(half_width_rad);
    marker_B = cam + dist * unit(bearing);
  }
  return FriendFix{marker_B - p.body.marker_B_m, from_laser};
}

Command control_step(const ControllerParams& p, ControllerState& s, const Observation& obs) {
  if (s.slot.conductor) return conductor_step(p);
  Command cmd;
  cmd.watch_ids = {s.slot.friend_id};
  FriendTrack& tr = s.track;
  const Pose2& odom = obs.odometry;

  // 1. Update the friend track from this frame (or predict it).
  s.friend_seen = false;
  if (obs.camera_fresh) {
    if (auto fix = locate_friend(p, obs, s.slot.friend_id)) {
      const Vec2 q = odom.position() + rotate(fix->p_B_m, odom.yaw_rad);
      if (tr.valid && obs.t_s > tr.last_update_s) {
        const double dt = obs.t_s - tr.last_update_s;
        const Vec2 v_raw = (q - tr.p_odom_m) / dt;
        const double a = std::min(1.0, dt / p.velocity_filter_s);
        tr.v_odom_m_s = tr.has_velocity ? Vec2(tr.v_odom_m_s + a * (v_raw - tr.v_odom_m_s)) : v_raw;
        tr.has_velocity = true;
      }
      tr.p_odom_m = q;
      tr.valid = true;
      tr.last_seen_s = tr.last_update_s = obs.t_s;
      s.friend_seen = true;
      s.friend_range_m = fix->p_B_m.norm();
      s.friend_bearing_rad = std::atan2(fix->p_B_m.y(), fix->p_B_m.x());
    }
  }
  if (tr.valid && !s.friend_seen) {
    if (obs.t_s - tr.last_seen_s > p.lost_timeout_s) {
      tr = FriendTrack{};
    } else {
      const double dt = obs.t_s - tr.last_update_s;
      tr.p_odom_m += tr.v_odom_m_s * dt;
      tr.last_update_s = obs.t_s;
    }
  }

  // 2. No friend: stand still and sweep the camera; after a fruitless sweep, turn as well so
  //    that a friend behind the pan range comes into view.
  if (!tr.valid) {
    if (std::abs(s.search_pan_target_rad) < 1e-9) {
      s.search_pan_target_rad = s.slot.camangle_rad >= 0 ? p.pan_max_rad : -p.pan_max_rad;
    }
    if (std::abs(obs.pan_rad - s.search_pan_target_rad) < deg_to_rad(3.0)) {
      s.search_pan_target_rad = -s.search_pan_target_rad;
      ++s.search_sweeps;
    }
    cmd.pan_target_rad = s.search_pan_target_rad;
    cmd.rspeed_rad_s = s.search_sweeps >= 2 ? 0.5 : 0.0;
    return cmd;
  }
  s.search_sweeps = 0;
  s.search_pan_target_rad = 0.0;

  // 3. Steer to the spot: the friend seen at camangle and d_desired, with the friend's heading
  //    taken from its estimated velocity (or our own while it stands still).
  const Vec2 friend_B = odom.to_local(tr.p_odom_m);
  const Vec2 v_friend_B = rotate(tr.v_odom_m_s, -odom.yaw_rad);
  const bool friend_moving = tr.has_velocity && v_friend_B.norm() > 0.05;
  const double friend_heading_B = friend_moving ? std::atan2(v_friend_B.y(), v_friend_B.x()) : 0.0;
  const Vec2 spot_B = friend_B - p.d_desired_m * unit(friend_heading_B + s.slot.camangle_rad);
  const Vec2 u = (friend_moving ? v_friend_B : Vec2::Zero()) + p.k_distance * spot_B;

  double heading_err = u.norm() > 0.02 ? std::atan2(u.y(), u.x()) : friend_heading_B;
  double tspeed = u.norm() * std::cos(heading_err);
  if (tspeed < 0.0 && spot_B.norm() < 0.6) {
    // The spot is a little behind: back up instead of turning around.
    heading_err = wrap_angle_rad(heading_err - kPi);
  } else {
    tspeed = std::max(tspeed, 0.0);
  }
  tspeed = std::clamp(tspeed, -p.reverse_speed_max_m_s, p.speed_max_m_s);
  double rspeed = std::clamp(p.k_bearing * heading_err, -p.rspeed_max_rad_s, p.rspeed_max_rad_s);

  // Last-resort clearance: do not drive into whatever the laser sees right ahead.
  if (tspeed > 0.0 && laser_min_in(obs, 0.0, deg_to_rad(20.0)) < p.min_clearance_m) tspeed = 0.0;

  cmd.tspeed_m_s = tspeed;
  cmd.rspeed_rad_s = rspeed;
  // 4. Keep the friend's marker in view: point the camera at the tracked position.
  const Vec2 marker_B = friend_B + p.body.marker_B_m;
  const Vec2 rel = marker_B - p.body.camera_mount_B_m;
  cmd.pan_target_rad = std::clamp(std::atan2(rel.y(), rel.x()), -p.pan_max_rad, p.pan_max_rad);
  return cmd;
}

}  // namespace formsim::control
