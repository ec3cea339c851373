#include "control/controller.h"
#include "control/range_view.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "test_robot.h"

namespace formsim::control {
namespace {

using testing::follower_of_robot_1;
using testing::friend_ahead;
using testing::pioneer_params;

TEST(Controller, LoneRobotLeadsAndDrivesStraight) {
  const ControllerParams p = pioneer_params();
  ControllerState s = initial_controller_state(p, 7, "line", 0.0);
  Observation o;
  o.t_s = 0.0;
  EXPECT_DOUBLE_EQ(control_step(p, s, o).tspeed_m_s, 0.0);  // still listening for heartbeats
  o.t_s = 1.0;
  const Command c = control_step(p, s, o);
  EXPECT_TRUE(s.know.slot.conductor);
  EXPECT_DOUBLE_EQ(c.tspeed_m_s, p.def.conductor_speed_m_s);
  EXPECT_DOUBLE_EQ(c.rspeed_rad_s, 0.0);
  EXPECT_DOUBLE_EQ(c.pan_target_rad, 0.0);
}

// A fix of a partly hidden friend has a guessed range: it changes neither the friend's velocity
// estimate nor, differenced against it, the next one's.
TEST(Controller, APartlyHiddenFriendSaysNothingOfItsSpeed) {
  const ControllerParams p = pioneer_params();
  ControllerState s = follower_of_robot_1();
  Observation clear = friend_ahead(p, 1, 1.5, 80.0);
  Observation hidden = clear;
  Blob& b = hidden.blobs[0];
  b.left_px = b.right_px - static_cast<int>(std::lround(0.4 * (b.right_px - b.left_px)));
  b.cx_px = 0.5 * (b.left_px + b.right_px);
  for (int i = 80; i <= 100; ++i) hidden.laser_ranges_m[static_cast<std::size_t>(i)] = 0.6;

  clear.t_s = 1.0;
  control_step(p, s, clear);
  ASSERT_TRUE(s.track.valid);
  clear.t_s = 1.1;
  control_step(p, s, clear);  // standing still
  const Vec2 v_before = s.track.v_odom_m_s;
  hidden.t_s = 1.2;
  control_step(p, s, hidden);
  EXPECT_TRUE(s.track.occluded_fix);
  EXPECT_EQ(s.track.v_odom_m_s, v_before);
  clear.t_s = 1.3;
  control_step(p, s, clear);
  EXPECT_FALSE(s.track.occluded_fix);
  EXPECT_EQ(s.track.v_odom_m_s, v_before);
}

// ... but a friend seen only partly hidden for longer (over a neighbour, round an obstacle) has
// its speed measured from fixes controller.occluded_velocity_baseline_s apart, from the middle of
// each fix's interval: else it kept the speed it had when it went behind, and the follower held a
// spot worked out from a stale heading (Table 5, a diamond's follower beside its neighbour for
// 30 s). Here it moves away at 0.3 m/s behind something 0.6 m ahead.
TEST(Controller, AFriendHiddenForLongHasItsSpeedMeasured) {
  const ControllerParams p = pioneer_params();
  ControllerState s = follower_of_robot_1();
  for (int i = 0; i <= 30; ++i) {
    const double t_s = 1.0 + 0.1 * i;
    Observation o = friend_ahead(p, 1, 1.5 + 0.3 * (t_s - 1.0), 80.0);
    Blob& b = o.blobs[0];
    b.left_px = b.right_px - static_cast<int>(std::lround(0.4 * (b.right_px - b.left_px)));
    b.cx_px = 0.5 * (b.left_px + b.right_px);
    for (int k = 80; k <= 100; ++k) o.laser_ranges_m[static_cast<std::size_t>(k)] = 0.6;
    o.t_s = t_s;
    control_step(p, s, o);
    ASSERT_TRUE(s.track.occluded_fix) << t_s;
    if (t_s < 1.0 + p.def.occluded_velocity_baseline_s - 1e-9) {
      EXPECT_FALSE(s.track.has_velocity) << t_s;
    }
  }
  ASSERT_TRUE(s.track.has_velocity);
  EXPECT_GT(s.track.v_odom_m_s.x(), 0.1);
  EXPECT_LT(s.track.v_odom_m_s.x(), 0.4);
  EXPECT_LT(std::abs(s.track.v_odom_m_s.y()), 0.05);
}

TEST(Controller, FollowerTooFarSpeedsUpTooCloseBacksOff) {
  const ControllerParams p = pioneer_params();
  ControllerState s;
  s.know.slot = {2, false, 1, 1, 0.0};
  const Command far = control_step(p, s, friend_ahead(p, 1, 1.5, 80.0));
  EXPECT_GT(far.tspeed_m_s, 0.3);
  EXPECT_NEAR(far.rspeed_rad_s, 0.0, 1e-6);
  ASSERT_EQ(far.watch_ids.size(), 1u);
  EXPECT_EQ(far.watch_ids[0], 1);
  ControllerState s2;
  s2.know.slot = s.know.slot;
  const Command close = control_step(p, s2, friend_ahead(p, 1, 0.1, 80.0));
  EXPECT_LE(close.tspeed_m_s, 0.0);
}

// A follower that sees no friend sweeps the camera, to the camangle's side first. Once the search
// turns the body (after that half sweep), the camera goes to the pan limit on the turn's side
// and stays there (its leading edge meets what the turn brings round), instead of sweeping back
// against the turn over what it has seen, until the blind sector behind has come round: 2 (180 -
// 100 - 24.3) deg = 111 deg with the Pioneer's pan range and view. Then it sweeps on.
TEST(Controller, SearchesByPanningWhenFriendUnseen) {
  const ControllerParams p = pioneer_params();
  ControllerState s;
  s.know.slot = {2, false, 1, 1, deg_to_rad(45)};
  Observation o;
  o.camera_fresh = true;
  o.camera = {177.0, 80.0, 160};
  const Command c = control_step(p, s, o);
  EXPECT_DOUBLE_EQ(c.tspeed_m_s, 0.0);
  EXPECT_DOUBLE_EQ(c.rspeed_rad_s, 0.0);
  EXPECT_NEAR(c.pan_target_rad, p.ptz.pan_max_rad, 1e-12);  // toward the camangle side first
  o.pan_rad = p.ptz.pan_max_rad;
  const Command c2 = control_step(p, s, o);
  EXPECT_NEAR(c2.pan_target_rad, -p.ptz.pan_max_rad, 1e-12);  // then sweeps back
  EXPECT_LT(c2.rspeed_rad_s, 0.0);  // and turns right, the way the camera sweeps
  o.pan_rad = -p.ptz.pan_max_rad;   // there, and held while the body turns right
  for (int deg = 0; deg <= 105; deg += 15) {
    o.odometry.yaw_rad = -deg_to_rad(deg);
    const Command held = control_step(p, s, o);
    EXPECT_NEAR(held.pan_target_rad, -p.ptz.pan_max_rad, 1e-12) << deg;
    EXPECT_LT(held.rspeed_rad_s, 0.0);
  }
  o.odometry.yaw_rad = -deg_to_rad(115);  // the blind sector has come round
  const Command on = control_step(p, s, o);
  EXPECT_NEAR(on.pan_target_rad, p.ptz.pan_max_rad, 1e-12);
  EXPECT_LT(on.rspeed_rad_s, 0.0);
}

// A friend expected at -90 deg (a line's left robot) and not in the first sweep, which went to the
// right limit: it is most likely just past that limit, so the body turns right at once, the camera
// held at the right limit, rather than sweeping back left and turning the long way round; once the
// blind sector has come round, the camera sweeps on.
TEST(Controller, SearchForAFriendExpectedBesideTurnsTowardItsSide) {
  const ControllerParams p = pioneer_params();
  ControllerState s;
  s.know.slot = {2, false, 1, 1, deg_to_rad(-90)};
  Observation o;
  o.camera_fresh = true;
  o.camera = {177.0, 80.0, 160};
  const Command c = control_step(p, s, o);
  EXPECT_DOUBLE_EQ(c.rspeed_rad_s, 0.0);
  EXPECT_NEAR(c.pan_target_rad, -p.ptz.pan_max_rad, 1e-12);
  o.pan_rad = -p.ptz.pan_max_rad;
  for (int deg = 0; deg <= 105; deg += 15) {
    o.odometry.yaw_rad = -deg_to_rad(deg);
    const Command held = control_step(p, s, o);
    EXPECT_NEAR(held.pan_target_rad, -p.ptz.pan_max_rad, 1e-12) << deg;
    EXPECT_LT(held.rspeed_rad_s, 0.0) << deg;
  }
  o.odometry.yaw_rad = -deg_to_rad(115);  // the blind sector has come round
  const Command on = control_step(p, s, o);
  EXPECT_NEAR(on.pan_target_rad, p.ptz.pan_max_rad, 1e-12);
  EXPECT_LT(on.rspeed_rad_s, 0.0);
}

// A face 0.15 m ahead of the laser (the look-ahead's own slowing and turning off here): the
// robot drives no faster than its drive's ramp can stop from before min_clearance_m, a control
// period late; nothing ahead, it drives at its speed.
// The conductor of a 7-robot line, the look-ahead's own slowing and turning off, its laser
// seeing nothing, after its first tick: the last resort alone limits its forward speed.
struct LastResortConductor {
  ControllerParams p = pioneer_params();
  ControllerState s;
  Observation o;
  LastResortConductor() {
    p.def.lookahead_slowdown = 0.0;
    p.def.k_avoid = 0.0;
    s = initial_controller_state(p, 7, "line", 0.0);
    o.laser_fov_rad = kPi;
    o.laser_range_max_m = 8.0;
    o.laser_ranges_m.assign(181, 8.0);
    control_step(p, s, o);
  }
};

TEST(Controller, ForwardSpeedIsWhatTheRampCanStopFrom) {
  LastResortConductor c;
  const ControllerParams& p = c.p;
  ControllerState& s = c.s;
  Observation& o = c.o;
  ASSERT_GT(p.body.drive_accel_limit_m_s2, 0.0);
  o.t_s = 1.0;
  EXPECT_DOUBLE_EQ(control_step(p, s, o).tspeed_m_s, p.def.conductor_speed_m_s);
  // A flat face 0.15 m ahead of the laser, across the heading.
  for (int i = 85; i <= 95; ++i)
    o.laser_ranges_m[static_cast<std::size_t>(i)] = 0.15 / std::cos(deg_to_rad(i - 90));
  o.t_s = 1.1;
  const double a = p.body.drive_accel_limit_m_s2, t = 1.0 / p.def.rate_hz;
  const double v = a * (std::sqrt(t * t + 2.0 * (0.15 - p.def.min_clearance_m) / a) - t);
  ASSERT_LT(v, p.def.conductor_speed_m_s);
  EXPECT_NEAR(control_step(p, s, o).tspeed_m_s, v, 1e-12);
  // Stopping from v: a control period at v, then the ramp's braking distance.
  EXPECT_NEAR(v * t + v * v / (2.0 * a), 0.15 - p.def.min_clearance_m, 1e-12);
}

// Something 0.15 m ahead of the laser but 49 deg to the right, in front of the right front corner
// (outside the +-20 deg cone): the same ramp limit as straight ahead. At 60 deg, as far ahead
// but beside the chassis' width plus the side margin, nothing limits the speed.
TEST(Controller, ForwardSpeedCountsWhatTheFrontCornersMeet) {
  LastResortConductor c;
  const ControllerParams& p = c.p;
  ControllerState& s = c.s;
  const Observation& o = c.o;
  const double ahead_m = 0.15;
  const auto hit_ahead = [&](int beam_deg) {
    Observation h = o;
    h.laser_ranges_m.assign(181, 8.0);
    h.laser_ranges_m[static_cast<std::size_t>(90 + beam_deg)] =
        ahead_m / std::cos(deg_to_rad(beam_deg));
    return h;
  };
  const double side_49_m = ahead_m * std::tan(deg_to_rad(49.0));
  const double side_60_m = ahead_m * std::tan(deg_to_rad(60.0));
  const double corridor_m = p.body.chassis_half_size_m.y() + p.def.min_clearance_side_margin_m;
  ASSERT_LT(side_49_m, corridor_m);
  ASSERT_GT(side_60_m, corridor_m);
  ASSERT_GT(deg_to_rad(49.0), p.def.min_clearance_half_angle_rad);
  const double a = p.body.drive_accel_limit_m_s2, t = 1.0 / p.def.rate_hz;
  const double v = a * (std::sqrt(t * t + 2.0 * (ahead_m - p.def.min_clearance_m) / a) - t);
  Observation corner = hit_ahead(-49);
  corner.t_s = 1.0;
  EXPECT_NEAR(control_step(p, s, corner).tspeed_m_s, v, 1e-9);
  Observation beside = hit_ahead(-60);
  beside.t_s = 1.1;
  EXPECT_DOUBLE_EQ(control_step(p, s, beside).tspeed_m_s, p.def.conductor_speed_m_s);
  // Closer than min_clearance_m ahead of the corner: no forward motion.
  Observation close = hit_ahead(-49);
  close.laser_ranges_m[41] = 0.5 * p.def.min_clearance_m / std::cos(deg_to_rad(49.0));
  close.t_s = 1.2;
  EXPECT_DOUBLE_EQ(control_step(p, s, close).tspeed_m_s, 0.0);
}

// A follower turning right toward its friend, a hit 2 cm ahead of the left half of its front face
// (a neighbour's corner that the turn would swing that half into): the turn is slowed until its
// arc over a control period is clear; without the rule it turns as it would.
TEST(Controller, ATurnDoesNotSwingTheChassisIntoAHitCloseBy) {
  ControllerParams p = pioneer_params();
  const ControllerState start = follower_of_robot_1();
  Observation o = friend_ahead(p, 1, 1.0, 150.0);  // far right in the image: turn right
  o.t_s = 1.0;
  ControllerState free_state = start;
  const Command free = control_step(p, free_state, o);
  ASSERT_LT(free.rspeed_rad_s, 0.0);
  o.laser_ranges_m[90 + 68] = std::hypot(0.04, 0.10);  // (0.20, 0.10) in B
  const double t = 1.0 / p.def.rate_hz;
  ControllerState on_state = start;
  const Command on = control_step(p, on_state, o);
  EXPECT_GT(on.rspeed_rad_s, free.rspeed_rad_s);
  EXPECT_LE(on.rspeed_rad_s, 0.0);
  EXPECT_TRUE(
      laser_arc_clear(p, o, on.tspeed_m_s, on.rspeed_rad_s, t, p.def.turn_clearance_margin_m));
  p.def.turn_clearance_margin_m = 0.0;
  ControllerState off_state = start;
  const Command off = control_step(p, off_state, o);
  EXPECT_LT(off.rspeed_rad_s, on.rspeed_rad_s);
  EXPECT_FALSE(laser_arc_clear(p, o, off.tspeed_m_s, off.rspeed_rad_s, t, 0.04));
}

// A laser fit of the friend 0.6 m from where the track has it, a tenth of a second after the
// last fix, fitted something else: not taken (the track keeps its position). The same fit
// friend_gate_s after the last fix taken is taken. A fix ranged by the marker alone is not gated.
TEST(Controller, ALaserFitFarFromTheTrackIsNotTaken) {
  const ControllerParams p = pioneer_params();
  ControllerState s = follower_of_robot_1();
  Observation o = friend_ahead(p, 1, 1.0, 80.0);
  o.t_s = 1.0;
  control_step(p, s, o);
  ASSERT_TRUE(s.track.valid);
  const Vec2 first = s.track.p_odom_m;
  EXPECT_NEAR(first.x(), 0.16 + 1.0 + 0.22 + 0.04, p.def.friend_refine_step_m);

  Observation jump = friend_ahead(p, 1, 1.6, 80.0);
  jump.t_s = 1.1;
  control_step(p, s, jump);
  EXPECT_FALSE(s.friend_seen);
  EXPECT_EQ(s.track.last_seen_s, 1.0);
  EXPECT_LT((s.track.p_odom_m - first).norm(), 0.1);

  jump.t_s = 1.0 + p.def.friend_gate_s + 0.1;
  control_step(p, s, jump);
  EXPECT_TRUE(s.friend_seen);
  EXPECT_NEAR(s.track.p_odom_m.x(), 0.16 + 1.6 + 0.22 + 0.04, p.def.friend_refine_step_m);

  // Ranged by the marker's width (nothing on the laser near it), 0.6 m nearer: taken.
  Observation marker_only = friend_ahead(p, 1, 1.0, 80.0);
  marker_only.laser_ranges_m.assign(181, 8.0);
  marker_only.t_s = jump.t_s + 0.1;
  control_step(p, s, marker_only);
  EXPECT_TRUE(s.friend_seen);
  EXPECT_LT(s.track.p_odom_m.x(), 0.16 + 1.6 + 0.22 + 0.04 - 0.3);
}

// A friend tracked 2 m ahead, unseen for 1 s, with an occluder 1 m ahead on the line of sight
// (from 5 deg right to 10 deg left): the follower heads past the occluder's nearer edge, the
// right one (sideways, driving), with the camera on the friend's estimate, rather than pressing
// on toward its spot behind the occluder.
TEST(Controller, RegainsTheLineOfSightRoundAnOccluder) {
  ControllerParams p = pioneer_params();
  p.def.regain.enabled = true;
  ControllerState s = follower_of_robot_1();
  s.track.valid = true;
  s.track.p_odom_m = Vec2(2.0, 0.0);
  s.track.last_seen_odom_m = Vec2(2.0, 0.0);
  s.track.last_seen_s = s.track.last_update_s = 0.0;
  Observation o = friend_ahead(p, 1, 1.0, 80.0);
  o.blobs.clear();  // hidden
  for (int i = 85; i <= 100; ++i) o.laser_ranges_m[static_cast<std::size_t>(i)] = 1.0;
  o.t_s = 1.0;
  const Command c = control_step(p, s, o);
  EXPECT_GT(c.tspeed_m_s, 0.0);
  EXPECT_LT(c.rspeed_rad_s, 0.0);                       // toward the right edge
  EXPECT_NEAR(c.pan_target_rad, 0.0, deg_to_rad(5.0));  // the camera stays on the estimate
  EXPECT_EQ(s.regain_side, -1.0);

  // The same without the regain: the follower goes on for its spot behind the occluder.
  p.def.regain.enabled = false;
  ControllerState s2 = s;
  s2.regain_side = 0.0;
  control_step(p, s2, o);
  EXPECT_EQ(s2.regain_side, 0.0);
}

// A friend never seen: the search turns in place at most turn_max_s, then drives on along the
// heading it began with (no turning in place for long).
TEST(Controller, SearchTurnsInPlaceOnlyForAWhile) {
  ControllerParams p = pioneer_params();
  p.def.regain.enabled = true;
  ControllerState s = follower_of_robot_1();
  Observation o;
  o.camera_fresh = true;
  o.camera = {177.0, 80.0, 160};
  o.laser_fov_rad = kPi;
  o.laser_range_max_m = 8.0;
  o.laser_ranges_m.assign(181, 8.0);
  s.search_sweeps = 1;  // a fruitless sweep done
  o.t_s = 10.0;
  Command c = control_step(p, s, o);
  EXPECT_EQ(c.tspeed_m_s, 0.0);
  EXPECT_NE(c.rspeed_rad_s, 0.0);  // turning in place, for now
  o.t_s = 10.0 + p.def.regain.turn_max_s + 0.1;
  o.odometry.yaw_rad = 0.1;  // nearly back on the heading the search began with
  c = control_step(p, s, o);
  EXPECT_GT(c.tspeed_m_s, 0.0);  // driving on
  EXPECT_TRUE(s.search_translating);
}

// radio.obstacle_broadcast: a conductor whose look-ahead meets an obstacle right of its path
// says so, with its id and its turn away from it (left); without the broadcast it says nothing.
TEST(Controller, ARobotSaysItMeetsAnObstacleAndWhichWayItTurns) {
  ControllerParams p = pioneer_params();
  for (const bool on : {true, false}) {
    p.radio.obstacle_broadcast = on;
    ControllerState s = initial_controller_state(p, 7, "line", 0.0);
    Observation o;
    o.t_s = 1.0;
    o.laser_fov_rad = kPi;
    o.laser_range_max_m = 8.0;
    o.laser_ranges_m.assign(181, 8.0);
    for (int i = 84; i <= 89; ++i) o.laser_ranges_m[static_cast<std::size_t>(i)] = 0.3;
    const Command c = control_step(p, s, o);
    ASSERT_TRUE(s.know.slot.conductor);
    ASSERT_TRUE(s.obstacle_ahead);
    EXPECT_GT(c.rspeed_rad_s, 0.0);
    if (!on) {
      EXPECT_FALSE(c.outbox.obstacle.has_value());
      continue;
    }
    ASSERT_TRUE(c.outbox.obstacle.has_value());
    EXPECT_EQ(c.outbox.obstacle->from_id, 7);
    EXPECT_EQ(c.outbox.obstacle->turn_sign, 1);
  }
}

// A follower too far behind its friend (it would speed up) hears that its friend meets an
// obstacle: it looks far ahead (the high aheadbuffer, not the low one of a robot with robots in
// front) and does not close in faster than the friend moves. Another robot's message, or the
// message gone stale, changes nothing.
TEST(Controller, AFollowerWhoseFriendEvadesLooksFarAheadAndHoldsBack) {
  ControllerParams p = pioneer_params();
  p.radio.obstacle_broadcast = true;
  // The message is heard at 1.1 s; the command looked at comes `after_s` later.
  auto run = [&](int from_id, double after_s) {
    ControllerState s = follower_of_robot_1();
    Observation o = friend_ahead(p, 1, 1.5, 80.0);
    o.t_s = 1.0;
    control_step(p, s, o);
    o = friend_ahead(p, 1, 1.53, 80.0);  // it moves on
    o.t_s = 1.1;
    o.inbox.obstacles = {ObstacleMessage{from_id, -1}};
    control_step(p, s, o);
    o = friend_ahead(p, 1, 1.56, 80.0);
    o.t_s = 1.1 + after_s;
    const Command c = control_step(p, s, o);
    return std::pair{c, s};
  };
  const auto [c, s] = run(1, 0.1);
  EXPECT_NEAR(s.friend_evading_until_s, 1.1 + p.def.friend_obstacle_hold_s, 1e-12);
  EXPECT_NEAR(s.aheadbuffer_m, p.def.aheadbuffer_high_factor * p.body.robot_size_m * s.know.n,
              1e-12);
  EXPECT_LE(c.tspeed_m_s, s.track.v_odom_m_s.norm() + 1e-12);
  EXPECT_LT(c.tspeed_m_s, 0.1);

  const auto [other, s_other] = run(5, 0.1);  // not its friend
  EXPECT_GT(other.tspeed_m_s, 0.3);
  EXPECT_NEAR(s_other.aheadbuffer_m, p.def.aheadbuffer_low_factor * p.body.robot_size_m, 1e-12);
  const auto [stale, s_stale] = run(1, p.def.friend_obstacle_hold_s + 0.2);  // gone stale
  EXPECT_GT(stale.tspeed_m_s, 0.3);
  EXPECT_NEAR(s_stale.aheadbuffer_m, p.def.aheadbuffer_low_factor * p.body.robot_size_m, 1e-12);
}

// A friend lost from view went on at the velocity it had: the follower looks for it where that
// carried it by now (not where it vanished), whether or not it said it was evading; a friend
// that stood still is looked for where it was.
TEST(Controller, ALostFriendIsLookedForWhereItsVelocityCarriedIt) {
  ControllerParams p = pioneer_params();
  p.radio.obstacle_broadcast = true;
  for (const bool moving : {true, false}) {
    for (const bool evading : {true, false}) {
      ControllerState s = follower_of_robot_1();
      s.track.valid = s.track.has_velocity = true;
      s.track.p_odom_m = s.track.last_seen_odom_m = Vec2(1.0, 0.0);
      s.track.v_odom_m_s = moving ? Vec2(0.0, 0.3) : Vec2::Zero();  // it went off to the left
      s.track.last_seen_s = s.track.last_update_s = 0.0;
      Observation o;
      o.camera = {177.0, 80.0, 160, 177.0, 60.0, 120};
      o.laser_fov_rad = kPi;
      o.laser_range_max_m = 8.0;
      o.laser_ranges_m.assign(181, 8.0);
      o.t_s = 0.1;
      if (evading) o.inbox.obstacles = {ObstacleMessage{1, 1}};
      control_step(p, s, o);
      o.inbox.obstacles.clear();
      o.t_s = p.def.lost_timeout_s + 1.0;
      const Command c = control_step(p, s, o);
      ASSERT_FALSE(s.track.valid);
      // Moving: the target is 1.5 m to the left of where it vanished, 1 m ahead, so the
      // follower turns left; otherwise it drives to the point 1 m straight ahead.
      if (moving) {
        EXPECT_GT(c.rspeed_rad_s, 0.5) << evading;
      } else {
        EXPECT_NEAR(c.rspeed_rad_s, 0.0, 1e-9) << evading;
        EXPECT_GT(c.tspeed_m_s, 0.0) << evading;
      }
    }
  }
}

// A follower that holds its spot learns the formation's velocity from its own odometry; a friend
// lost while going back against it (round an obstacle's end, which it comes forward from again)
// is looked for along the formation's velocity, not chased backward. With
// controller.chase_formation_filter_s 0, it is chased along its own.
TEST(Controller, ALostFriendGoingBackIsLookedForAlongTheFormation) {
  ControllerParams p = pioneer_params();
  for (const double filter_s : {p.def.chase_formation_filter_s, 0.0}) {
    p.def.chase_formation_filter_s = filter_s;
    ControllerState s = follower_of_robot_1();
    Observation o = friend_ahead(p, 1, 1.5, 80.0);
    for (int i = 0; i <= 100; ++i) {  // 10 s holding its spot, both driving +x at 0.3 m/s
      o.t_s = 1.0 + 0.1 * i;
      o.odometry = {0.03 * i, 0.0, 0.0};
      s.know.in_place = true;  // as the last tick found it
      control_step(p, s, o);
      ASSERT_TRUE(s.friend_seen) << i;
    }
    if (filter_s > 0.0) {
      EXPECT_NEAR(s.formation_v_odom_m_s.x(), 0.3, 0.03);
      EXPECT_NEAR(s.formation_v_odom_m_s.y(), 0.0, 1e-9);
    } else {
      EXPECT_EQ(s.formation_v_odom_m_s, Vec2::Zero());
    }
    s.track.v_odom_m_s = Vec2(-0.3, 0.3);  // it turned back left round something, and vanished
    o.blobs.clear();
    o.laser_ranges_m.assign(181, 8.0);
    const double last_seen_s = o.t_s;
    for (o.t_s = last_seen_s + 0.1; o.t_s < last_seen_s + p.def.lost_timeout_s + 1.0; o.t_s += 0.1)
      control_step(p, s, o);
    const Command c = control_step(p, s, o);
    ASSERT_FALSE(s.track.valid);
    ASSERT_TRUE(s.lost_friend_odom_m.has_value());
    if (filter_s > 0.0) {  // along the formation: straight on
      EXPECT_NEAR(c.rspeed_rad_s, 0.0, 0.05);
      EXPECT_GT(c.tspeed_m_s, 0.0);
    } else {  // back to the left
      EXPECT_GT(c.rspeed_rad_s, 0.5);
    }
  }
}

// A lost friend's estimate just inside the laser's right edge, behind a wall that blocks the
// right and ahead: the chase takes the way round to the left. A tick later the follower has
// turned a little left, which puts the estimate just out of the laser's view: it holds the way
// round for controller.chase_commit_s, where without the hold it turns back right toward the
// estimate (the two took turns tick by tick, and the follower stood beside wall2 for 15 s).
TEST(Controller, AChaseHoldsTheWayRoundItChose) {
  for (const double commit_s : {2.0, 0.0}) {
    ControllerParams p = pioneer_params();
    p.def.chase_commit_s = commit_s;
    ControllerState s = follower_of_robot_1(-kPi / 2);
    s.lost_friend_odom_m = Vec2(0.3, -3.0);  // 84 deg to the right, 3 m off
    s.lost_at_s = s.lost_seen_s = 5.0;
    Observation o;
    o.camera = {177.0, 80.0, 160, 177.0, 60.0, 120};
    o.laser_fov_rad = kPi;
    o.laser_range_max_m = 8.0;
    o.laser_ranges_m.assign(181, 8.0);
    for (int i = 0; i < 181; ++i)  // a wall from the right to 30 deg left of ahead, 0.6 m off
      if (i - 90 < 30) o.laser_ranges_m[static_cast<std::size_t>(i)] = 0.6;
    o.t_s = 6.0;
    const Command first = control_step(p, s, o);
    ASSERT_TRUE(s.lost_friend_odom_m.has_value());
    EXPECT_GT(first.rspeed_rad_s, 0.0);  // round to the left
    o.t_s = 6.1;
    o.odometry.yaw_rad = 0.15;  // the estimate now 93 deg to the right: out of view
    const Command second = control_step(p, s, o);
    if (commit_s > 0.0)
      EXPECT_GT(second.rspeed_rad_s, 0.0) << "holds the way round";
    else
      EXPECT_LT(second.rspeed_rad_s, 0.0) << "turns back toward the estimate";
  }
}

// Beside a wall on its left that runs on ahead, with its spot beyond the wall (the spot's
// direction points into it), the only free way is straight ahead: the follower drives that way
// at its correction's component along it, up to controller.detour_speed_floor_m_s, rather than
// crawling (its speed was scaled by the angle of the correction from the body as well: here
// 0.105 m/s, and beside a wall's end in Table 5 0.01 m/s for 16 s). Its friend is seen over the
// wall, at 80 deg.
TEST(Controller, ADetourAlongAWallDoesNotCrawl) {
  const ControllerParams p = pioneer_params();
  ControllerState s = follower_of_robot_1(deg_to_rad(-90));  // the spot: the friend's left
  Observation o = friend_ahead(p, 1, 1.75, 80.0);
  o.pan_rad = deg_to_rad(80);
  // The wall: 0.3 m to the left of the laser, to 1.2 m ahead of it.
  for (int i = 0; i <= 180; ++i) {
    const double phi = deg_to_rad(i - 90);
    const double r = phi > 0.0 ? 0.3 / std::sin(phi) : 8.0;
    o.laser_ranges_m[static_cast<std::size_t>(i)] = r * std::cos(phi) <= 1.2 ? r : 8.0;
  }
  o.t_s = 1.0;
  const Command c = control_step(p, s, o);
  ASSERT_TRUE(s.friend_seen);
  EXPECT_NEAR(c.tspeed_m_s, p.def.detour_speed_floor_m_s, 1e-12);  // its component is more
  EXPECT_LT(std::abs(c.rspeed_rad_s), 0.5);  // along the free way, not into the wall
}

// A follower's correction feeds its friend's velocity forward. Here the friend, moving ahead at
// 0.3 m/s, jumps sideways between two fixes (3 cm further on, 5 cm to the right): how much the
// friend-track's velocity and the fed-forward one change, for a follower at camangle_rad.
struct Swing {
  Vec2 track, feedforward;
};
Swing swing_after_a_jump(const ControllerParams& p, double camangle_rad, bool in_place) {
  const Vec2 v0(0.3, 0.0);
  ControllerState s = follower_of_robot_1(camangle_rad);
  Observation o = friend_ahead(p, 1, 0.5, 80.0);
  o.t_s = 1.0;
  control_step(p, s, o);
  EXPECT_TRUE(s.track.valid);
  s.track.has_velocity = true;
  s.track.v_odom_m_s = s.track.v_feedforward_odom_m_s = v0;
  s.know.in_place = in_place;
  o = friend_ahead(p, 1, 0.53, 92.0);
  o.t_s = 1.1;
  control_step(p, s, o);
  return {s.track.v_odom_m_s - v0, s.track.v_feedforward_odom_m_s - v0};
}

// While a follower beside its friend (a line's) holds its spot the fed-forward estimate is
// controller.feedforward_filter_in_place_s slow, so a friend swinging about its own spot is not
// copied down the chain; out of place it is the friend-track's own (forming keeps pace).
TEST(Controller, InPlaceTheFeedForwardDoesNotCopyTheFriendsSwings) {
  const ControllerParams p = pioneer_params();
  for (const bool in_place : {false, true}) {
    const Swing w = swing_after_a_jump(p, kPi / 2, in_place);
    ASSERT_LT(w.track.y(), -0.02);
    if (!in_place)
      EXPECT_EQ(w.feedforward, w.track);
    else
      EXPECT_LT((w.feedforward -
                 w.track * (p.def.velocity_filter_s / p.def.feedforward_filter_in_place_s))
                    .norm(),
                1e-12);
  }
}

// ... but a follower behind its friend (a column's) feeds the friend-track's velocity forward in
// place as well (a slower copy lags, and the lag grows down a long chain), and one at 45 deg
// (a diamond's) the halfway filter, by sin^2 of its camangle.
TEST(Controller, InPlaceTheFeedForwardOfAFriendAheadIsTheTracks) {
  const ControllerParams p = pioneer_params();
  for (const double camangle_deg : {0.0, 45.0}) {
    const Swing w = swing_after_a_jump(p, deg_to_rad(camangle_deg), true);
    ASSERT_LT(w.track.y(), -0.02) << camangle_deg;
    const double filter_s =
        camangle_deg == 0.0 ? p.def.velocity_filter_s
                            : 0.5 * (p.def.velocity_filter_s + p.def.feedforward_filter_in_place_s);
    EXPECT_LT((w.feedforward - w.track * (p.def.velocity_filter_s / filter_s)).norm(), 1e-12)
        << camangle_deg;
  }
}

// Two robots face to face each wait for the other (here at the last-resort stop: a laser range
// closer than min_clearance ahead). A follower out of place that has neither moved nor turned for
// controller.stuck_after_s backs off for stuck_backoff_s, then tries again. Its friend is 1.5 m
// away, 40 deg to the left; the odometry says it stands.
TEST(Controller, AFollowerStuckFaceToFaceBacksOff) {
  const ControllerParams p = pioneer_params();
  ControllerState s = follower_of_robot_1();
  Observation o = friend_ahead(p, 1, 1.5, 80.0);
  o.pan_rad = deg_to_rad(40);
  for (int i = 85; i <= 95; ++i) o.laser_ranges_m[static_cast<std::size_t>(i)] = 8.0;
  for (int i = 125; i <= 135; ++i) o.laser_ranges_m[static_cast<std::size_t>(i)] = 1.5;
  for (int i = 75; i <= 105; ++i) o.laser_ranges_m[static_cast<std::size_t>(i)] = 0.05;
  const double t0 = 1.0, after = p.def.stuck_after_s, back = p.def.stuck_backoff_s;
  for (int i = 0; i * 0.1 < after + back + 0.5; ++i) {
    o.t_s = t0 + 0.1 * i;
    const Command c = control_step(p, s, o);
    ASSERT_TRUE(s.friend_seen);
    const double held_s = o.t_s - t0;
    if (held_s < after - 1e-9 || held_s > after + back + 1e-9) {
      EXPECT_EQ(c.tspeed_m_s, 0.0) << held_s;
    } else if (held_s < after + back - 1e-9) {
      EXPECT_NEAR(c.tspeed_m_s, -p.def.chase_reverse_frac * p.def.chase_speed_m_s, 1e-12) << held_s;
    }
  }
}

}  // namespace
}  // namespace formsim::control
