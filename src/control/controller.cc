#include "control/controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "control/range_view.h"
#include "control/search_sweep.h"
#include "formation/shape.h"

namespace formsim::control {
namespace {

Vec2 rotate(const Vec2& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

double heartbeat_period_s(const ControllerParams& p) { return 1.0 / p.radio.heartbeat_hz; }
double conductor_msg_period_s(const ControllerParams& p) { return 1.0 / p.radio.conductor_msg_hz; }

}  // namespace

ControllerState initial_controller_state(const ControllerParams& p, int my_id,
                                         const std::string& formation, double t_s) {
  ControllerState s;
  s.know.my_id = my_id;
  s.know.formation = formation;
  s.know.conductor_speed_m_s = p.def.conductor_speed_m_s;
  s.know.listening_until_s = t_s + p.def.listen_heartbeat_periods * heartbeat_period_s(p);
  update_chain(s.know, p.formations);
  return s;
}

namespace {

// A turn the turn clearance cut this long ago still counts as holding the robot (the cut comes
// and goes as the robot rocks): its stuck clock runs though its friend is out of view.
constexpr double kTurnHeldS = 1.0;

// A chase's way round is held (ControllerDef::chase_commit_s) only when it was chosen with the
// target this close inside the edge of the laser's view, where a tick's turn takes it out.
const double kChaseHoldEdgeRad = deg_to_rad(20.0);

// Listeners and operator orders; true if my friend changed (the old track is then useless).
bool listen(const ControllerParams& p, ControllerState& s, const Observation& obs) {
  WhatDoIKnow& k = s.know;
  const int friend_before = k.slot.friend_id;
  channel_n_listener(k, obs.inbox, obs.t_s, p.radio.timeout_s, p.formations);
  if (obs.orders.conductor_speed_m_s) k.conductor_speed_m_s = *obs.orders.conductor_speed_m_s;
  if (k.slot.conductor && obs.orders.switch_to && *obs.orders.switch_to != k.formation &&
      p.formations.lookup(*obs.orders.switch_to, k.n)) {
    k.formation = *obs.orders.switch_to;
    update_chain(k, p.formations);
    s.last_conductor_msg_s = -1e9;  // announce the switch at once
    s.announce_switch_until_s =
        obs.t_s + p.def.announce_switch_msg_periods * conductor_msg_period_s(p);
  }
  channel_c_listener(k, obs.inbox, p.formations);
  return k.slot.friend_id != friend_before;
}

void talk(const ControllerParams& p, ControllerState& s, const Observation& obs, Command& cmd) {
  constexpr double kEps = 1e-9;
  if (obs.t_s - s.last_heartbeat_s >= heartbeat_period_s(p) - kEps) {
    cmd.outbox.heartbeat = true;
    s.last_heartbeat_s = obs.t_s;
  }
  const bool announcing = s.know.slot.conductor || obs.t_s < s.announce_switch_until_s;
  if (announcing && obs.t_s - s.last_conductor_msg_s >= conductor_msg_period_s(p) - kEps) {
    cmd.outbox.conductor = ConductorMessage{s.know.my_id, s.know.formation};
    s.last_conductor_msg_s = obs.t_s;
  }
}

// Conductor's get-in-place: straight ahead on the heading it had when it took the lead, and
// gradually back to it after an obstacle (or a bump) turned it away. The paper stores the heading
// when the obstacle is met; the heading at promotion is the same heading unless something
// already pushed the robot off it, so holding it from promotion on also undoes collisions.
void conductor_get_in_place(const ControllerParams& p, ControllerState& s, const Observation& obs,
                            Command& cmd) {
  WhatDoIKnow& k = s.know;
  cmd.tspeed_m_s = k.conductor_speed_m_s;
  cmd.rspeed_rad_s = 0.0;
  cmd.pan_target_rad = 0.0;
  if (!k.heading_stored) {
    k.heading_stored = true;
    k.stored_heading_rad = obs.odometry.yaw_rad;
  }
  const double err = wrap_angle_rad(k.stored_heading_rad - obs.odometry.yaw_rad);
  cmd.rspeed_rad_s =
      std::clamp(p.def.heading_return_gain * err, -p.rspeed_max_rad_s, p.rspeed_max_rad_s);
}

// The laser's view of a friend estimated at target_B: whether a hit nearer than the estimate
// (by regain.occlusion_margin_m) hides it, and if so the bearings in B just past the occluder's
// two edges: walking the beams outward from the target's bearing, the first that reaches as far
// as the friend (a line of sight at that distance).
struct Occlusion {
  bool hidden = false;
  double range_m = 0.0;                       // the occluder's nearest hit near the bearing
  std::optional<double> left_rad, right_rad;  // the first free beams on either side
};
Occlusion occlusion_of(const ControllerParams& p, const Observation& obs, const Vec2& target_B) {
  Occlusion o;
  const std::size_t n = obs.laser_ranges_m.size();
  if (n < 2) return o;
  const Vec2 rel = target_B - p.body.laser_mount_B_m;
  const double bearing = std::atan2(rel.y(), rel.x());
  if (std::abs(bearing) > obs.laser_fov_rad / 2) return o;  // behind: the laser cannot tell
  const double near = laser_min_in(obs, bearing, p.def.regain.window_rad);
  if (!(near < rel.norm() - p.def.regain.occlusion_margin_m)) return o;
  o.hidden = true;
  o.range_m = near;
  const double step = obs.laser_fov_rad / static_cast<double>(n - 1);
  const double first = -obs.laser_fov_rad / 2;
  const auto i0 = static_cast<long>(std::lround((bearing - first) / step));
  const double clear = rel.norm() - p.def.regain.occlusion_margin_m;
  for (long i = i0; i < static_cast<long>(n); ++i)
    if (obs.laser_ranges_m[static_cast<std::size_t>(i)] > clear) {
      o.left_rad = first + step * static_cast<double>(i);
      break;
    }
  for (long i = i0; i >= 0; --i)
    if (obs.laser_ranges_m[static_cast<std::size_t>(i)] > clear) {
      o.right_rad = first + step * static_cast<double>(i);
      break;
    }
  return o;
}

// Round a hidden friend's occluder: toward the edge nearer the friend's bearing (kept once
// chosen), aimed a robot's half-width plus margin past it, along what the laser shows free; the
// camera on the friend's estimate, so that it is seen as soon as the view opens. False when the
// occluder has no edge in view (then the caller searches).
bool regain_line_of_sight(const ControllerParams& p, ControllerState& s, const Observation& obs,
                          const Vec2& target_B, const Occlusion& occ, Command& cmd) {
  const Vec2 rel = target_B - p.body.laser_mount_B_m;
  const double bearing = std::atan2(rel.y(), rel.x());
  if (s.regain_side == 0.0 || (s.regain_side > 0 ? !occ.left_rad : !occ.right_rad)) {
    if (!occ.left_rad && !occ.right_rad) return false;
    if (!occ.right_rad)
      s.regain_side = 1.0;
    else if (!occ.left_rad)
      s.regain_side = -1.0;
    else
      s.regain_side = *occ.left_rad - bearing <= bearing - *occ.right_rad ? 1.0 : -1.0;
  }
  const double edge = s.regain_side > 0 ? *occ.left_rad : *occ.right_rad;
  const double past = std::atan2(p.body.chassis_half_size_m.y() + p.def.free_path_side_margin_m,
                                 std::max(occ.range_m, 1e-3));
  const double want = edge + s.regain_side * past;
  const auto dir =
      free_direction_toward(p, obs, want, std::min(p.def.chase_clearance_m, occ.range_m + 0.5));
  // Too close to turn in place (a corner would swing into it), or hemmed in: back off.
  if (dir && laser_min_in(obs, 0.0, p.def.chase_backoff_half_angle_rad) > p.def.chase_backoff_m) {
    cmd.tspeed_m_s =
        std::abs(*dir) < p.def.chase_drive_half_angle_rad ? p.def.regain.speed_m_s : 0.0;
    cmd.rspeed_rad_s = std::clamp(p.def.k_bearing * *dir, -p.rspeed_max_rad_s, p.rspeed_max_rad_s);
  } else {
    cmd.tspeed_m_s = -p.def.chase_reverse_frac * p.def.chase_speed_m_s;
    cmd.rspeed_rad_s = std::copysign(p.def.chase_reverse_turn_rad_s, want);
  }
  const Vec2 cam_rel = target_B + p.body.marker_B_m - p.body.camera_mount_B_m;
  cmd.pan_target_rad =
      std::clamp(std::atan2(cam_rel.y(), cam_rel.x()), -p.ptz.pan_max_rad, p.ptz.pan_max_rad);
  return true;
}

// A laser fit far from where the track predicts the friend (further than it can have moved
// since its last fix, plus the fit's own error) fitted something else: in the obstacle field, a
// box beside the friend read as the friend 0.4 and 1.2 m off, and the jumps went into its
// velocity. Such a fit is not taken, for up to friend_gate_s since the last fix taken. Fixes
// ranged by the marker alone are not gated (gating them slowed forming: a friend beyond the pan
// range, a sliver at the image's border, read far off, turned its follower toward it sooner than
// a search).
bool laser_fit_jumps(const ControllerParams& p, const FriendTrack& tr, const Observation& obs,
                     const FriendFix& fix) {
  if (!tr.valid || !fix.from_laser) return false;
  const double since_s = obs.t_s - tr.last_seen_s;
  if (since_s > p.def.friend_gate_s) return false;
  const Pose2& odom = obs.odometry;
  const Vec2 q = odom.position() + rotate(fix.p_B_m, odom.yaw_rad);
  const Vec2 predicted = tr.p_odom_m + tr.v_odom_m_s * (obs.t_s - tr.last_update_s);
  const double tol_m =
      p.speed_max_m_s * since_s +
      std::max(p.def.friend_gate_m, p.def.friend_gate_range_frac * fix.p_B_m.norm());
  return (q - predicted).norm() > tol_m;
}

// The time constant of the friend's velocity as it is fed forward. In place (at the last tick),
// a friend abeam (a line's +-90 deg) has its swings about its own spot filtered out, else each
// follower copies them and a line swings. A friend ahead (a column) has its velocity fed forward
// as fast as it is tracked: a slower copy lags, and the lag grows down a long chain (32 robots
// in a column snaked 10 deg at the tail with any slower copy). Between, by sin^2 of camangle.
double feedforward_filter_s(const ControllerParams& p, const WhatDoIKnow& k) {
  if (!k.in_place) return p.def.velocity_filter_s;
  const double abeam = std::sin(k.slot.camangle_rad);
  return p.def.velocity_filter_s +
         abeam * abeam * (p.def.feedforward_filter_in_place_s - p.def.velocity_filter_s);
}

// Follower's get-in-place. Returns the friend's position in B when it is tracked.
std::optional<Vec2> follower_get_in_place(const ControllerParams& p, ControllerState& s,
                                          const Observation& obs, Command& cmd) {
  WhatDoIKnow& k = s.know;
  cmd.watch_ids = {k.slot.friend_id};
  FriendTrack& tr = s.track;
  const Pose2& odom = obs.odometry;

  // 0. The formation's velocity: this follower's own while it held its spot (at the last tick)
  //    with its friend tracked.
  if (p.def.chase_formation_filter_s > 0.0 && obs.t_s > s.last_odom_s) {
    const double dt = obs.t_s - s.last_odom_s;
    if (k.in_place && tr.valid && dt < 1.0)  // a longer gap (listening again) is no velocity
      s.formation_v_odom_m_s += std::min(1.0, dt / p.def.chase_formation_filter_s) *
                                ((odom.position() - s.last_odom_m) / dt - s.formation_v_odom_m_s);
  }
  s.last_odom_m = odom.position();
  s.last_odom_s = obs.t_s;

  // 1. Update the friend track from this frame (or predict it).
  s.friend_seen = false;
  if (obs.camera_fresh) {
    std::optional<FriendFix> fix = locate_friend(p.def, p.body, obs, k.slot.friend_id);
    if (fix && laser_fit_jumps(p, tr, obs, *fix)) fix.reset();
    if (fix) {
      Vec2 p_B = fix->p_B_m;
      if (fix->occluded && tr.valid) {
        // Partly hidden: where the track predicts it, as far as the camera ray allows.
        const Vec2 seg = fix->p_B_m - fix->near_p_B_m;
        const double f = std::clamp((odom.to_local(tr.p_odom_m) - fix->near_p_B_m).dot(seg) /
                                        std::max(seg.squaredNorm(), 1e-12),
                                    0.0, 1.0);
        p_B = fix->near_p_B_m + f * seg;
      }
      const Vec2 q = odom.position() + rotate(p_B, odom.yaw_rad);
      // The middle of a hidden friend's interval, unbiased by the track's prediction.
      const Vec2 q_mid =
          fix->occluded
              ? Vec2(odom.position() + rotate(0.5 * (fix->p_B_m + fix->near_p_B_m), odom.yaw_rad))
              : q;
      // A hidden friend's range is a guess within an interval: one fix against the last says
      // nothing of its speed. Hidden for longer, fixes a baseline apart do: else a friend seen
      // only over a neighbour keeps the speed it had when it went behind it, and the follower
      // holds a spot worked out from a stale heading.
      const auto low_pass = [&](const Vec2& v_raw, double dt) {
        const auto step = [&](Vec2& v, double tau_s) {
          v += std::min(1.0, dt / tau_s) * (v_raw - v);
          if (v.norm() > p.speed_max_m_s) v *= p.speed_max_m_s / v.norm();
        };
        step(tr.v_odom_m_s, p.def.velocity_filter_s);
        step(tr.v_feedforward_odom_m_s, feedforward_filter_s(p, k));
        tr.has_velocity = true;
      };
      if (tr.valid && obs.t_s > tr.last_update_s) {
        const double dt = obs.t_s - tr.last_update_s;
        if (!fix->occluded && !tr.occluded_fix) {
          // Low-pass from rest: one differenced pair of fixes is too noisy to extrapolate (5 cm
          // of fix error over 0.1 s reads as 0.5 m/s). No robot moves faster than speed_max.
          low_pass((q - tr.p_odom_m) / dt, dt);
        } else if (fix->occluded && tr.occluded_anchor_s >= 0.0 &&
                   obs.t_s - tr.occluded_anchor_s >= p.def.occluded_velocity_baseline_s) {
          low_pass((q_mid - tr.occluded_anchor_odom_m) / (obs.t_s - tr.occluded_anchor_s), dt);
          if (obs.t_s - tr.occluded_anchor_s >= 2.0 * p.def.occluded_velocity_baseline_s)
            tr.occluded_anchor_odom_m = q_mid, tr.occluded_anchor_s = obs.t_s;
        }
      }
      if (!fix->occluded) {
        tr.occluded_anchor_s = -1.0;
      } else if (tr.occluded_anchor_s < 0.0) {
        tr.occluded_anchor_s = obs.t_s;
        tr.occluded_anchor_odom_m = q_mid;
      }
      tr.p_odom_m = tr.last_seen_odom_m = q;
      tr.occluded_fix = fix->occluded;
      tr.valid = true;
      tr.last_seen_s = tr.last_update_s = obs.t_s;
      s.friend_seen = true;
      s.friend_range_m = p_B.norm();
      s.friend_bearing_rad = std::atan2(p_B.y(), p_B.x());
    }
  }
  if (tr.valid && !s.friend_seen) {
    if (obs.t_s - tr.last_seen_s > p.def.lost_timeout_s) {
      // Where it was last seen: the prediction since then may have drifted anywhere.
      s.lost_friend_odom_m = tr.last_seen_odom_m;
      s.lost_at_s = obs.t_s;
      s.lost_friend_v_odom_m_s = tr.v_odom_m_s;
      if (tr.v_odom_m_s.dot(s.formation_v_odom_m_s) < 0.0)  // going back: it will come forward
        s.lost_friend_v_odom_m_s = s.formation_v_odom_m_s;
      s.lost_seen_s = tr.last_seen_s;
      tr = FriendTrack{};
    } else {
      tr.p_odom_m += tr.v_odom_m_s * (obs.t_s - tr.last_update_s);
      tr.last_update_s = obs.t_s;
    }
  }

  if (s.friend_seen) s.regain_side = 0.0;
  // 1b. A friend unseen for a while whose estimate the laser shows behind an obstacle: move to
  //     see it again instead of waiting where it vanished. The estimate is the track's while it
  //     predicts, then the last fix moved on at the velocity it had, for a while.
  if (p.def.regain.enabled && !s.friend_seen) {
    std::optional<Vec2> hidden_odom;
    if (tr.valid && obs.t_s - tr.last_seen_s > p.def.regain.after_s) {
      hidden_odom = tr.p_odom_m;
    } else if (!tr.valid && s.lost_friend_odom_m &&
               obs.t_s - s.lost_at_s < p.def.chase_lost_friend_s) {
      const double dt = std::min(obs.t_s - s.lost_seen_s, p.def.regain.prediction_max_s);
      hidden_odom = *s.lost_friend_odom_m + dt * s.lost_friend_v_odom_m_s;
    }
    if (hidden_odom) {
      const Vec2 target_B = odom.to_local(*hidden_odom);
      const Occlusion occ = occlusion_of(p, obs, target_B);
      if (occ.hidden && regain_line_of_sight(p, s, obs, target_B, occ, cmd)) {
        k.in_place = false;
        s.search_turn_since_s = -1.0;
        return std::nullopt;
      }
    }
  }

  // 2. No friend: stand still and sweep the camera, starting on the camangle's side; after a
  //    fruitless sweep, turn as well so that a friend behind the pan range comes into view.
  //    A friend lost after it was followed (typically behind an obstacle it went around) is
  //    first looked for where its last velocity has carried it since it was last seen, driving
  //    there around what the laser sees.
  if (!tr.valid) {
    k.in_place = false;
    if (s.lost_friend_odom_m && obs.t_s - s.lost_at_s < p.def.chase_lost_friend_s) {
      // It went on at the velocity it had (the formation moves on; an evading friend went on
      // round its obstacle), so it is looked for where that has carried it by now.
      const double predict_max_s =
          p.def.regain.enabled ? p.def.regain.prediction_max_s : p.def.chase_lost_friend_s;
      const Vec2 target_odom =
          *s.lost_friend_odom_m +
          std::min(obs.t_s - s.lost_seen_s, predict_max_s) * s.lost_friend_v_odom_m_s;
      const Vec2 target_B = odom.to_local(target_odom);
      if (target_B.norm() > p.def.chase_arrival_frac * p.d_desired_m) {
        const double want = std::atan2(target_B.y(), target_B.x());
        // Round what is in the way, the formation's way when the ways round are about as near.
        std::optional<double> formation_B;
        if (s.formation_v_odom_m_s.norm() > 0.05) {
          const Vec2 f = rotate(s.formation_v_odom_m_s, -odom.yaw_rad);
          formation_B = std::atan2(f.y(), f.x());
        }
        // A way round chosen near the edge of the laser's view is held for a while: there the
        // target's own direction (out of view: turn toward it) and the way round (in view but
        // blocked: go round) took turns, tick by tick, and the robot stood.
        double aim = want;
        if (obs.t_s < s.chase_commit_until_s)
          aim = wrap_angle_rad(s.chase_commit_yaw_odom_rad - odom.yaw_rad);
        const auto dir = free_direction_toward(p, obs, aim, p.def.chase_clearance_m, std::nullopt,
                                               formation_B, p.def.chase_tie_rad);
        const double half_fov_rad = obs.laser_fov_rad / 2;
        if (obs.t_s >= s.chase_commit_until_s && dir && std::abs(want) <= half_fov_rad &&
            std::abs(want) > half_fov_rad - kChaseHoldEdgeRad &&
            std::abs(*dir - want) > p.def.free_direction_step_rad) {
          s.chase_commit_until_s = obs.t_s + p.def.chase_commit_s;
          s.chase_commit_yaw_odom_rad = odom.yaw_rad + *dir;
        }
        // Too close to turn in place (a corner would swing into it), or hemmed in: back off.
        if (dir &&
            laser_min_in(obs, 0.0, p.def.chase_backoff_half_angle_rad) > p.def.chase_backoff_m) {
          // A lost friend's estimate moves on: chase it faster than it moves.
          const double speed =
              p.def.regain.enabled ? p.def.regain.speed_m_s : p.def.chase_speed_m_s;
          cmd.tspeed_m_s = std::abs(*dir) < p.def.chase_drive_half_angle_rad ? speed : 0.0;
          cmd.rspeed_rad_s =
              std::clamp(p.def.k_bearing * *dir, -p.rspeed_max_rad_s, p.rspeed_max_rad_s);
        } else {
          cmd.tspeed_m_s = -p.def.chase_reverse_frac * p.def.chase_speed_m_s;
          cmd.rspeed_rad_s = std::copysign(p.def.chase_reverse_turn_rad_s, want);
        }
        cmd.pan_target_rad = sweep_pan(p, s, obs, k.slot.camangle_rad, false);
        return std::nullopt;
      }
      s.lost_friend_odom_m.reset();  // got there and it is not in view: search in place
    }
    cmd.pan_target_rad = sweep_pan(p, s, obs, k.slot.camangle_rad, !p.def.regain.enabled);
    // After a fruitless sweep the friend is behind the pan range: turn as well, one way, until
    // the sweeping camera has covered the blind sector behind.
    cmd.rspeed_rad_s = s.search_sweeps >= 1 ? s.search_turn_sign * p.def.search_turn_rad_s : 0.0;
    // Never turn in place for long: after turn_max_s, move on along the heading the search began
    // with (a friend out of the camera's reach from here may be in reach from further along),
    // turning back to it on an arc, for translate_s of driving; then turn in place again.
    if (p.def.regain.enabled && s.search_sweeps >= 1) {
      if (s.search_turn_since_s < 0.0) {
        s.search_turn_since_s = obs.t_s;
        s.search_heading_rad = odom.yaw_rad;  // the search's first turn: where it headed
      }
      if (!s.search_translating && obs.t_s - s.search_turn_since_s >= p.def.regain.turn_max_s) {
        s.search_translating = true;
        s.search_drive_since_s = -1.0;
      }
      if (s.search_translating) {
        const double want = wrap_angle_rad(s.search_heading_rad - odom.yaw_rad);
        const auto dir = free_direction_toward(p, obs, want, p.def.chase_clearance_m);
        if (dir && std::abs(*dir) < p.def.chase_drive_half_angle_rad) {
          cmd.tspeed_m_s = p.def.chase_speed_m_s;
          cmd.rspeed_rad_s =
              std::clamp(p.def.k_bearing * *dir, -p.rspeed_max_rad_s, p.rspeed_max_rad_s);
          if (s.search_drive_since_s < 0.0) s.search_drive_since_s = obs.t_s;
        } else if (dir && laser_min_in(obs, 0.0, p.def.chase_backoff_half_angle_rad) >
                              p.def.chase_backoff_m) {
          cmd.tspeed_m_s = p.def.chase_reverse_frac * p.def.chase_speed_m_s;  // an arc
          cmd.rspeed_rad_s = std::copysign(p.rspeed_max_rad_s, *dir);
        } else {
          cmd.tspeed_m_s = -p.def.chase_reverse_frac * p.def.chase_speed_m_s;
          cmd.rspeed_rad_s = std::copysign(p.def.chase_reverse_turn_rad_s, want);
        }
        if (s.search_drive_since_s >= 0.0 &&
            obs.t_s - s.search_drive_since_s >= p.def.regain.translate_s) {
          s.search_translating = false;
          s.search_turn_since_s = obs.t_s;
        }
      }
    }
    return std::nullopt;
  }
  s.search_sweeps = 0;
  s.search_pan_target_rad = 0.0;
  s.search_hold_yaw_rad.reset();
  s.search_hold_turned_rad = 0.0;
  s.search_turn_since_s = -1.0;
  s.search_translating = false;
  s.search_drive_since_s = -1.0;

  // 3. Steer to the spot: the friend seen at camangle and d_desired, with the friend's heading
  //    taken from its estimated velocity (or our own while it stands still). The corrections are
  //    proportional to the position error, whose components are the distance and centring errors.
  const Vec2 friend_B = odom.to_local(tr.p_odom_m);
  const Vec2 v_friend_B = rotate(tr.v_odom_m_s, -odom.yaw_rad);
  const bool friend_moving = tr.has_velocity && v_friend_B.norm() > p.def.friend_moving_min_m_s;
  const double friend_heading_B = friend_moving ? std::atan2(v_friend_B.y(), v_friend_B.x()) : 0.0;
  const Vec2 spot_B =
      friend_B - p.d_desired_m * heading_vector(friend_heading_B + k.slot.camangle_rad);
  const bool in_dead_zone = p.def.dead_zone && spot_B.norm() < p.def.dead_zone_m;
  // The friend's velocity fed forward: the slow estimate while it is near the track's; a friend
  // that turns or changes speed (the two part by more than feedforward_change) at the track's.
  Vec2 v_feedforward_B = Vec2::Zero();
  if (friend_moving) {
    const Vec2& v_slow = tr.v_feedforward_odom_m_s;
    const bool changes = (tr.v_odom_m_s - v_slow).norm() > p.def.feedforward_change_m_s;
    v_feedforward_B = changes ? v_friend_B : rotate(v_slow, -odom.yaw_rad);
  }
  const Vec2 u = v_feedforward_B + (in_dead_zone ? Vec2::Zero() : Vec2(p.def.k_distance * spot_B));

  double heading_err =
      u.norm() > p.def.steer_min_command_m_s ? std::atan2(u.y(), u.x()) : friend_heading_B;
  double tspeed = u.norm() * std::cos(heading_err);
  if (tspeed < 0.0 && spot_B.norm() < p.def.backup_max_spot_distance_m) {
    heading_err = wrap_angle_rad(heading_err - kPi);  // a little behind: back up, don't turn
  } else {
    tspeed = std::max(tspeed, 0.0);
  }
  // Around obstacles to the spot: when the way there is blocked (a wall the friend went round),
  // head for the nearest free direction instead of pressing on into it.
  // Only while out of place: holding a spot beside neighbours is the look-ahead's business.
  if (tspeed > 0.0 && spot_B.norm() > p.def.detour_min_spot_distance_m) {
    const double reach = std::min(p.def.chase_clearance_m, spot_B.norm());
    if (const auto dir = free_direction_toward(p, obs, heading_err, reach, friend_B);
        dir && std::abs(*dir - heading_err) > 1e-9) {
      // u's component along the free direction, scaled by how well the body faces u; but at
      // least that component scaled by how well the body faces the free way, up to a floor:
      // beside a wall whose end it must pass first, the free way is ahead while u points into
      // the wall, and the first alone stalled it there.
      const double along = u.norm() * std::max(0.0, std::cos(*dir - heading_err));
      tspeed =
          std::max(along * std::max(0.0, std::cos(heading_err)),
                   std::min(along * std::max(0.0, std::cos(*dir)), p.def.detour_speed_floor_m_s));
      heading_err = *dir;
    }
  }
  cmd.tspeed_m_s = std::clamp(tspeed, -p.def.reverse_speed_max_m_s, p.speed_max_m_s);
  cmd.rspeed_rad_s =
      std::clamp(p.def.k_bearing * heading_err, -p.rspeed_max_rad_s, p.rspeed_max_rad_s);

  // Placement history for the aheadbuffer.
  k.in_place = spot_B.norm() < p.def.in_place_tolerance_frac * p.d_desired_m;
  if (k.in_place) {
    k.been_in_place = true;
    k.out_of_place_since_s = obs.t_s;
  }

  // 4. Keep the friend's marker in view: point the camera at the tracked position.
  const Vec2 rel = friend_B + p.body.marker_B_m - p.body.camera_mount_B_m;
  cmd.pan_target_rad =
      std::clamp(std::atan2(rel.y(), rel.x()), -p.ptz.pan_max_rad, p.ptz.pan_max_rad);
  return friend_B;
}

// Whether this robot's friend said, lately, that it evades an obstacle (radio.obstacle_broadcast).
bool friend_evading(const ControllerState& s, double t_s) {
  return t_s <= s.friend_evading_until_s;
}

// Obstacle messages heard this tick: the friend's is noted (the others' are not this robot's
// business: it follows only its friend). Which way the friend turns is not used: the follower's
// own look-ahead, looking far ahead, finds the way round.
void hear_obstacles(const ControllerParams& p, ControllerState& s, const Observation& obs) {
  for (const ObstacleMessage& m : obs.inbox.obstacles) {
    if (m.from_id != s.know.slot.friend_id || s.know.slot.conductor) continue;
    s.friend_evading_until_s = obs.t_s + p.def.friend_obstacle_hold_s;
  }
}

// The aheadbuffer: always high for the conductor; for a follower low until it has been in place,
// when it has been out of place for long, or when it has robots in front in the formation.
double aheadbuffer(const ControllerParams& p, const ControllerState& s, double t_s) {
  const WhatDoIKnow& k = s.know;
  const double size = p.body.robot_size_m;
  const double high = p.def.aheadbuffer_high_factor * size * k.n;
  if (k.slot.conductor) return high;
  const double low = p.def.aheadbuffer_low_factor * size;
  const bool out_long = !k.in_place && t_s - k.out_of_place_since_s > p.def.out_of_place_long_s;
  const bool robots_in_front = std::abs(k.slot.camangle_rad) < kPi / 2 - p.def.in_front_margin_rad;
  // The friend says it meets an obstacle: this robot will meet it too, look far ahead.
  if (friend_evading(s, t_s)) return high;
  return (!k.been_in_place || out_long || robots_in_front) ? low : high;
}

// The conductor's look-ahead covers the formation behind it: its box is widened by the lateral
// extent of the desired spots that trail it (robots abreast of it look ahead for themselves, and
// would otherwise sit in its box).
LookAheadWidening formation_widening(const ControllerParams& p, const WhatDoIKnow& k) {
  LookAheadWidening w;
  w.from_m = p.def.lookahead_widening_from_m;
  const auto chain = known_chain(k, p.formations);
  const auto spots = formation::desired_spots(chain, p.d_desired_m);
  for (const formation::Spot& spot : spots) {
    if (spot.x_m > -p.def.widening_behind_frac * p.d_desired_m) continue;
    w.left_m = std::max(w.left_m, spot.y_m);
    w.right_m = std::max(w.right_m, -spot.y_m);
  }
  return w;
}

Command decide(const ControllerParams& p, ControllerState& s, const Observation& obs) {
  Command cmd;
  WhatDoIKnow& k = s.know;
  if (listen(p, s, obs)) {
    s.track = FriendTrack{};
    s.lost_friend_odom_m.reset();
    s.friend_evading_until_s = -1e9;
  }
  hear_obstacles(p, s, obs);
  talk(p, s, obs, cmd);
  if (obs.t_s < k.listening_until_s) return cmd;  // not yet heard who is out there

  std::optional<Vec2> friend_B;
  if (!k.slot.conductor) k.heading_stored = false;  // a later promotion stores its own heading
  if (k.slot.conductor) {
    conductor_get_in_place(p, s, obs, cmd);
  } else {
    friend_B = follower_get_in_place(p, s, obs, cmd);
  }

  // Holding back while the friend evades: no closing in on it, toward what it evades.
  if (friend_B && friend_evading(s, obs.t_s) && s.track.has_velocity)
    cmd.tspeed_m_s = std::min(cmd.tspeed_m_s, s.track.v_odom_m_s.norm());

  s.aheadbuffer_m = aheadbuffer(p, s, obs.t_s);
  const double rspeed_before_look_ahead = cmd.rspeed_rad_s;
  const LookAheadResult la =
      look_ahead(p.body, p.def, obs, cmd.tspeed_m_s, cmd.rspeed_rad_s, s.aheadbuffer_m, friend_B,
                 p.body.chassis_half_size_m.norm() + p.def.friend_ignore_margin_m,
                 k.slot.conductor ? formation_widening(p, k) : LookAheadWidening{});
  s.obstacle_ahead = la.obstacle_in_path;
  cmd.tspeed_m_s = la.tspeed_m_s;
  cmd.rspeed_rad_s = std::clamp(la.rspeed_rad_s, -p.rspeed_max_rad_s, p.rspeed_max_rad_s);
  if (p.radio.obstacle_broadcast && la.obstacle_in_path) {
    const double push = la.rspeed_rad_s - rspeed_before_look_ahead;
    cmd.outbox.obstacle = ObstacleMessage{k.my_id, push > 1e-9 ? 1 : (push < -1e-9 ? -1 : 0)};
  }

  // Last resort: no forward motion with something right in front (sonar, then laser).
  if (cmd.tspeed_m_s > 0.0) {
    if (sonar_echo_within(p, obs, 0.0)) cmd.tspeed_m_s = 0.0;
    const double ahead_m =
        std::min(laser_min_in(obs, 0.0, p.def.min_clearance_half_angle_rad),
                 laser_min_in_corridor(p, obs, p.def.min_clearance_side_margin_m));
    if (ahead_m < p.def.min_clearance_m) cmd.tspeed_m_s = 0.0;
    // ... and no faster than the drive's ramp can stop from before min_clearance_m, a control
    // period late: v t + v^2 / (2 a) <= the free range ahead. Else a follower closing on its
    // friend (whom the look-ahead ignores) as the friend slows rear-ends it, and the next one
    // does the same: a wave of bumps down a column.
    const double a = p.body.drive_accel_limit_m_s2, t = 1.0 / p.def.rate_hz;
    const double free_m = ahead_m - p.def.min_clearance_m;
    if (a > 0.0 && free_m >= 0.0)
      cmd.tspeed_m_s = std::min(cmd.tspeed_m_s, a * (std::sqrt(t * t + 2.0 * free_m / a) - t));
  }
  // A follower out of place that has neither moved nor turned for long (two robots face to face,
  // each turning back and forth between the free ways round the other, or held by the stops
  // above and below) backs off for a while, so that one of them makes room. With its friend out
  // of view it may be standing to search; held by the turn clearance it is not.
  if (!k.slot.conductor && p.def.stuck_after_s > 0.0) {
    const Pose2& odom = obs.odometry;
    const bool turn_held = obs.t_s - s.turn_cut_at_s <= kTurnHeldS;
    if (!(friend_B || turn_held) || k.in_place || s.stuck_since_s < 0.0 ||
        (odom.position() - s.stuck_ref_odom_m).norm() > p.def.stuck_move_m ||
        std::abs(wrap_angle_rad(odom.yaw_rad - s.stuck_ref_yaw_rad)) > p.def.stuck_turn_rad) {
      s.stuck_ref_odom_m = odom.position();
      s.stuck_ref_yaw_rad = odom.yaw_rad;
      s.stuck_since_s = obs.t_s;
    } else if (obs.t_s - s.stuck_since_s >= p.def.stuck_after_s) {
      s.backing_off_until_s = obs.t_s + p.def.stuck_backoff_s;
      s.stuck_since_s = obs.t_s + p.def.stuck_backoff_s;  // counts again once it has backed off
    }
    if (obs.t_s < s.backing_off_until_s && !sonar_echo_within(p, obs, kPi))
      cmd.tspeed_m_s = -p.def.chase_reverse_frac * p.def.chase_speed_m_s;
  }
  // Last of all, no turn that swings a corner into what the laser shows close by (two robots
  // turning in place corner to corner: neither's cone nor corridor sees the other's corner), on
  // the arc of the final forward speed. The turn is slowed in eighths, to none at worst. Where
  // driving straight on closes on a hit too, that is the stops' above to judge, and the turn
  // (perhaps away from it) is left as it is.
  const double turn_margin_m = p.def.turn_clearance_margin_m;
  const double t = 1.0 / p.def.rate_hz;
  if (turn_margin_m > 0.0 && cmd.rspeed_rad_s != 0.0 &&
      laser_arc_clear(p, obs, cmd.tspeed_m_s, 0.0, t, turn_margin_m)) {
    const double w = cmd.rspeed_rad_s;
    constexpr int kEighths = 8;
    int keep = kEighths;
    while (keep > 0 &&
           !laser_arc_clear(p, obs, cmd.tspeed_m_s, w * keep / kEighths, t, turn_margin_m))
      --keep;
    cmd.rspeed_rad_s = w * keep / kEighths;
    if (keep < kEighths) s.turn_cut_at_s = obs.t_s;
  }
  return cmd;
}

}  // namespace

Command control_step(const ControllerParams& p, ControllerState& s, const Observation& obs) {
  Command cmd = decide(p, s, obs);
  // A pan unit in velocity mode gets a rate: proportional to the angle error the encoder shows.
  if (p.ptz.mode == PtzMode::velocity)
    cmd.pan_rate_rad_s =
        std::clamp(p.ptz.k_velocity_rad_s_per_rad * (cmd.pan_target_rad - obs.pan_rad),
                   -p.ptz.pan_speed_max_rad_s, p.ptz.pan_speed_max_rad_s);
  return cmd;
}

Command control_step(const ControllerParams& p, ControllerState& s, const Observation& obs,
                     ControllerTelemetry& telemetry) {
  Command cmd = control_step(p, s, obs);
  telemetry = telemetry_of(s, cmd);
  return cmd;
}

ControllerTelemetry telemetry_of(const ControllerState& s, const Command& last) {
  ControllerTelemetry t;
  const formation::ChainSlot& slot = s.know.slot;
  t.conductor = slot.conductor;
  t.friend_id = slot.friend_id;
  t.camangle_rad = slot.camangle_rad;
  t.watch_ids = last.watch_ids;
  if (t.watch_ids.empty() && !slot.conductor && slot.friend_id >= 0)
    t.watch_ids.push_back(slot.friend_id);
  t.obstacle_ahead = s.obstacle_ahead;
  t.aheadbuffer_m = s.aheadbuffer_m;
  t.friend_seen = s.friend_seen;
  t.friend_range_m = s.friend_range_m;
  t.friend_bearing_rad = s.friend_bearing_rad;
  return t;
}

}  // namespace formsim::control
