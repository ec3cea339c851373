#pragma once
// The Fredslund-Mataric controller of one robot (paper, section 3): WhatDoIKnow maintained by the
// two radio listeners, then the main behaviour: read sensors, send the heartbeat, default speeds,
// get-in-place (conductor: straight, back to its stored heading after an obstacle; follower: find
// the friend's marker, hold the distance by laser and keep it at camangle), look-ahead with the
// aheadbuffer, and the sonar as the last-resort stop. Observation in, Command out; all state lives
// in ControllerState, owned by the runner. The robot never learns its world pose.
#include <optional>

#include "control/body_geometry.h"
#include "control/formation.h"
#include "control/look_ahead.h"
#include "control/observation.h"
#include "control/what_do_i_know.h"
#include "core/math.h"

namespace formsim::control {

struct ControllerParams {
  double d_desired_m = 0.7;
  double conductor_speed_m_s = 0.3;
  double speed_max_m_s = 0.6;
  double reverse_speed_max_m_s = 0.3;
  double rspeed_max_rad_s = 1.5;
  double k_bearing = 1.5;   // rad/s of rspeed per rad of heading error toward the spot
  double k_distance = 1.0;  // 1/s: m/s of correction per m of position error
  double pan_max_rad = deg_to_rad(100.0);
  double pan_speed_max_rad_s = deg_to_rad(80.0);
  bool pan_velocity_mode = false;  // the pan unit takes rates (Player ptz velocity mode)
  double k_pan_velocity_rad_s_per_rad = 4.0;
  double lost_timeout_s = 4.0;  // keep predicting (and following) a friend not seen for this long
  // Time constant of the friend velocity estimate, whose direction is the formation's heading at
  // the friend. Slow on purpose: when a conductor swerves round an obstacle, a fast estimate
  // swings the robots on the inside of the turn round behind the obstacle.
  double velocity_filter_s = 1.2;
  double search_turn_rad_s = 0.8;  // body turn rate while searching after a fruitless pan sweep
  // A friend lost after it was followed is looked for where it was last seen, for this long,
  // driving at chase_speed along directions the laser shows free for chase_clearance.
  double chase_lost_friend_s = 20.0;
  double chase_speed_m_s = 0.3;
  double chase_clearance_m = 1.0;
  double chase_backoff_m = 0.3;
  double detour_min_spot_distance_m =
      0.3;  // detours around obstacles only this far from the spot   // laser range ahead (+-60
            // deg) below which it backs off first
  double min_clearance_m = 0.12;  // last resort: no forward drive with anything this close ahead
  BodyGeometry body;

  // Radio.
  double heartbeat_period_s = 0.2;
  double conductor_msg_period_s = 0.5;
  double radio_timeout_s = 1.0;
  formation::FormationLibrary formations;

  // Look-ahead and placement.
  LookAheadParams look_ahead;
  double aheadbuffer_high_factor = 0.6;  // high aheadbuffer = factor * robot-size * N
  // Low aheadbuffer. The paper sets it to robot-size (its robots were 25 cm at 0.7 m spacing);
  // a 44 cm Pioneer at the same spacing would then see its neighbours as obstacles, so half.
  double aheadbuffer_low_factor = 0.5;
  double out_of_place_long_s = 5.0;
  double in_place_tolerance_frac = 0.1;  // "in place": within this fraction of d of the spot
  double sonar_stop_m = 0.15;
  double sonar_stop_half_angle_rad = deg_to_rad(35.0);  // which transducers count as ahead
  double heading_return_gain = 0.5;
  bool dead_zone = false;
  double dead_zone_m = 0.05;
};

// A friend estimate in the odometry frame.
struct FriendTrack {
  bool valid = false;
  Vec2 p_odom_m = Vec2::Zero();          // friend's B origin
  Vec2 v_odom_m_s = Vec2::Zero();        // its velocity (low-pass filtered)
  Vec2 last_seen_odom_m = Vec2::Zero();  // where it was at the last fix
  double last_seen_s = -1e9;
  double last_update_s = -1e9;
  bool has_velocity = false;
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
  double search_turn_sign = 1.0;           // +1 left, -1 right: the search turn's direction
  std::optional<Vec2> lost_friend_odom_m;  // where a followed friend was last seen, once lost
  double lost_at_s = -1e9;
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

// A friend measurement from one frame: its B origin in the observer's B frame.
struct FriendFix {
  Vec2 p_B_m;
  bool from_laser;  // false: range from the marker's apparent width
};
std::optional<FriendFix> locate_friend(const ControllerParams& params, const Observation& obs,
                                       int friend_id);

}  // namespace formsim::control
