#pragma once
// The Fredslund-Mataric controller of one robot (paper, section 3): WhatDoIKnow maintained by the
// two radio listeners, then the main behaviour: read sensors, send the heartbeat, default speeds,
// get-in-place (conductor: straight, back to its stored heading after an obstacle; follower: find
// the friend's marker, hold the distance by laser and keep it at camangle), look-ahead with the
// aheadbuffer, and the sonar as the last-resort stop. Observation in, Command out; all state lives
// in ControllerState, owned by the runner. The robot never learns its world pose.
#include <optional>

#include "control/friend_fix.h"
#include "control/look_ahead.h"
#include "control/observation.h"
#include "control/telemetry.h"
#include "control/what_do_i_know.h"
#include "core/body_geometry.h"
#include "core/controller_def.h"
#include "core/math.h"
#include "core/ptz_def.h"
#include "core/radio_params.h"
#include "formation/library.h"

namespace formsim::control {

// Everything one controller runs on: its own settings as the world gives them (`def`), and what
// the robot knows of the rest of the world. eval::controller_params_for derives it from the world
// in one place; the members below `def` are copies of other sections or values derived from them.
struct ControllerParams {
  ControllerDef def;                                          // the world's `controller` section
  double d_desired_m = formation::kDefaultDesiredDistance_m;  // formation.d_desired_m
  // The controller's speed limits capped by the robot's (derived).
  double speed_max_m_s = ControllerDef{}.follower_speed_max_m_s;
  double rspeed_max_rad_s = ControllerDef{}.rspeed_max_rad_s;
  PtzDef ptz;                              // the camera's pan unit, which the controller commands
  BodyGeometry body;                       // derived from the robot model (model::body_geometry)
  RadioParams radio;                       // the world's `radio` section
  formation::FormationLibrary formations;  // the world's custom formations, then the built-ins
};

// A friend estimate in the odometry frame.
struct FriendTrack {
  bool valid = false;
  Vec2 p_odom_m = Vec2::Zero();    // friend's B origin
  Vec2 v_odom_m_s = Vec2::Zero();  // its velocity (low-pass filtered)
  // The same, for the feed-forward of the follower's correction: slower while it is in place.
  Vec2 v_feedforward_odom_m_s = Vec2::Zero();
  Vec2 last_seen_odom_m = Vec2::Zero();  // where it was at the last fix
  double last_seen_s = -1e9;
  double last_update_s = -1e9;
  bool has_velocity = false;
  bool occluded_fix = false;  // the last fix was of a partly hidden friend (FriendFix::occluded)
  // While the fixes are of a partly hidden friend, the one its velocity is measured from (the
  // middle of its interval) and when (< 0: the last fix was not of a hidden friend).
  double occluded_anchor_s = -1.0;
  Vec2 occluded_anchor_odom_m = Vec2::Zero();
};

struct ControllerState {
  WhatDoIKnow know;  // know.slot is this robot's place in the chain
  FriendTrack track;
  double last_heartbeat_s = -1e9;
  double last_conductor_msg_s = -1e9;
  // A conductor that switches formation keeps announcing the switch for a while even when the
  // new formation makes another robot the conductor (line -> column hands over to the lowest id).
  double announce_switch_until_s = -1e9;
  double search_pan_target_rad = 0.0;
  int search_sweeps = 0;
  double search_turn_sign = 1.0;  // +1 left, -1 right: the search turn's direction
  // The camera held at the pan limit on the turn's side (sweep_pan): the heading it was last
  // held at and how far the body has turned while held (the hold ends once that has brought the
  // blind sector behind round).
  std::optional<double> search_hold_yaw_rad;
  double search_hold_turned_rad = 0.0;
  std::optional<Vec2> lost_friend_odom_m;  // where a followed friend was last seen, once lost
  double lost_at_s = -1e9;
  Vec2 lost_friend_v_odom_m_s = Vec2::Zero();  // its velocity estimate then
  double lost_seen_s = -1e9;                   // when it was last seen
  // The formation's velocity as this follower lived it (ControllerDef::chase_formation_filter_s)
  // and its odometry position at the last tick.
  Vec2 formation_v_odom_m_s = Vec2::Zero();
  Vec2 last_odom_m = Vec2::Zero();
  double last_odom_s = -1e9;
  double regain_side = 0.0;            // +1: round the occluder's left edge, -1 right
  double search_turn_since_s = -1.0;   // the search's turn in place began (< 0: none)
  bool search_translating = false;     // ... then it moves on along search_heading
  double search_drive_since_s = -1.0;  // it drives since (< 0: still turning back)
  double search_heading_rad = 0.0;     // odometry heading when the search first turned
  // The friend's obstacle messages (radio.obstacle_broadcast): it evades until its last message
  // plus friend_obstacle_hold_s.
  double friend_evading_until_s = -1e9;
  // Where a follower out of place was when it last moved or turned, since when (< 0: not yet
  // known), and until when it backs off.
  Vec2 stuck_ref_odom_m = Vec2::Zero();
  double stuck_ref_yaw_rad = 0.0;
  double stuck_since_s = -1.0;
  double backing_off_until_s = -1e9;
  double turn_cut_at_s = -1e9;  // when the turn clearance last slowed a turn
  // The chase's way round a blocked target direction: held until then, in odometry.
  double chase_commit_until_s = -1e9;
  double chase_commit_yaw_odom_rad = 0.0;
  // Diagnostics for logs and tests.
  bool friend_seen = false;
  double friend_range_m = 0.0;      // last measured distance to the friend (B origins)
  double friend_bearing_rad = 0.0;  // last measured bearing of the friend from B
  bool obstacle_ahead = false;      // the look-ahead saw something this tick
  double aheadbuffer_m = 0.0;       // the aheadbuffer used this tick
};

// A robot's state at power-on: it knows its id, the initial formation and the conductor's default
// speed, nothing else; it listens for one heartbeat period before moving.
ControllerState initial_controller_state(const ControllerParams& params, int my_id,
                                         const std::string& formation, double t_s);

// One control tick.
Command control_step(const ControllerParams& params, ControllerState& state,
                     const Observation& obs);
// The same, also reporting what the controller believes after the tick.
Command control_step(const ControllerParams& params, ControllerState& state, const Observation& obs,
                     ControllerTelemetry& telemetry);
// What a controller in `state` reports, `last` being its latest Command (a default Command
// before its first tick).
ControllerTelemetry telemetry_of(const ControllerState& state, const Command& last);

}  // namespace formsim::control
