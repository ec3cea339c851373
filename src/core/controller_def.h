#pragma once
// The formation controller's settings: the world's `controller` section (one key per member; the
// names carry the units, and a `_rad` member is a `_deg` key in the file). Plain data in the
// style of Box2D's b2*Def: the defaults live in the member initialisers and nowhere else.
// control::ControllerParams holds one as `def`, beside what the controller knows of the rest of
// the world.
#include "core/math.h"

namespace formsim {

// Regaining the line of sight to a friend hidden behind an obstacle, rather than waiting for it
// where it vanished, and searching without turning in place for long: the `controller.regain`
// map. Off: with it on, the paper battery lost (the Pioneer's Table 5 over seeds 1-30: 164 -> 130
// of 180), nearly all of it the search's drive-on, which breaks forming (a follower that has
// turned turn_max_s drives off along its heading before it has found its friend). The occlusion
// part alone (turn_max_s 1000): the Pioneer 162, but the 25 cm robot 168 -> 131, its obstacle
// field 30 -> 1 of 30 (among robot-sized boxes a friend is often hidden, and the sidestep breaks
// the formation).
struct RegainDef {
  bool enabled = false;
  double after_s = 0.5;  // a friend unseen this long, whose estimate the laser shows hidden
  // A laser hit this much short of the friend's estimated position hides it ...
  double occlusion_margin_m = 0.35;
  double window_rad = deg_to_rad(4.0);  // ... among the beams this close to its bearing
  double speed_m_s = 0.4;  // driving round the occluder's edge, or after a lost friend's estimate
  double prediction_max_s = 10.0;  // a lost friend's estimate moves on at most this long
  // Searching in place: turn at most this long, then drive this long along free space.
  double turn_max_s = 4.0;
  double translate_s = 2.0;
};

struct ControllerDef {
  double rate_hz = 10.0;  // control ticks per second

  // Speeds.
  double conductor_speed_m_s = 0.3;     // the conductor's default speed
  double follower_speed_max_m_s = 0.6;  // capped by the robot's max_speed_m_s
  double reverse_speed_max_m_s = 0.3;   // a follower a little ahead of its spot backs up
  // Below the PTZ's 80 deg/s, so that the camera can counter-rotate and keep the friend in view;
  // capped by the robot's max_rspeed_rad_s.
  double rspeed_max_rad_s = deg_to_rad(45.0);

  // Proportional gains of the follower.
  double k_bearing = 1.5;            // rad/s of rspeed per rad of heading error toward the spot
  double k_distance = 1.0;           // 1/s: m/s of correction per m of position error
  double heading_return_gain = 0.5;  // conductor: rad/s per rad back to its stored heading

  // Radio timing in units of the radio's own periods.
  double listen_heartbeat_periods = 1.5;     // a robot listens this long before it moves
  double announce_switch_msg_periods = 3.0;  // a switching conductor keeps announcing this long

  // Friend fix: the camera's bearing, the range from the laser beams near it.
  double friend_laser_window_margin_rad = deg_to_rad(4.0);  // beams within the blob's width + this
  double friend_laser_residual_cap_m = 0.3;  // one beam's error counts at most this much
  double friend_scan_min_m = 0.2;            // the range scan starts here ...
  double friend_scan_step_m = 0.05;          // ... in these steps up to the laser's reach
  double friend_refine_step_m = 0.002;       // then refines within one step of the best
  // The marker's image is never wider than it should be at its range, only narrower when
  // something hides part of it. A marker narrower than this fraction of its width at the
  // laser's range (less a pixel) means the laser saw an occluder in front of the friend: the
  // range is then the marker's width's (0: always the laser's).
  double friend_occluded_width_frac = 0.6;
  // Friend track.
  // A laser fit of the friend farther than max(friend_gate_m, friend_gate_range_frac x range),
  // plus its top speed times the time since the last fix taken, from the track's prediction is
  // not taken, for up to friend_gate_s since the last fix taken (0: every fix taken).
  double friend_gate_m = 0.15;
  double friend_gate_range_frac = 0.15;
  double friend_gate_s = 0.5;
  double lost_timeout_s = 4.0;  // keep predicting (and following) a friend not seen for this long
  // Time constant of the friend velocity estimate, whose direction is the formation's heading at
  // the friend. Slow on purpose: when a conductor swerves round an obstacle, a fast estimate
  // swings the robots on the inside of the turn round behind the obstacle.
  double velocity_filter_s = 1.2;
  // The follower's correction feeds the friend's velocity forward; while it holds its spot, from
  // an estimate this slow. The friend's own corrections about its spot are then not copied down
  // the chain, where each follower amplified them (the Pioneer's 6-line: the outer pair swung
  // 0.56-0.96 m apart with a 4.5 s period, 78.5 % in formation after ft2). Out of place it is
  // velocity_filter_s, so forming keeps pace. This is for a friend abeam (camangle +-90 deg); a
  // friend ahead (a column's) is fed forward at velocity_filter_s in place too, and camangles
  // between by sin^2(camangle): a slower copy of a friend ahead lags, and the lag grows down a
  // chain (a 32-robot column snaked 10 deg at the tail and never formed).
  double feedforward_filter_in_place_s = 3.0;
  // ... but not while the friend turns or changes speed: when the slow estimate is this far off
  // the friend-track's, the track's is fed forward (else the formation lags round obstacles).
  double feedforward_change_m_s = 0.04;
  double friend_moving_min_m_s = 0.05;  // slower: the friend stands, take our own heading
  // A friend seen only partly hidden has its velocity measured from fixes at least this far
  // apart (each such fix is a guess within an interval).
  double occluded_velocity_baseline_s = 1.0;
  // Laser points within the friend's chassis half-diagonal + this of its position are the friend.
  double friend_ignore_margin_m = 0.1;
  // ... but closer than this to our front and in our path the friend slows us, to nothing at the
  // bumper (0: off). Off by default: 0.1 m cut robot-robot contacts in the 10-seed paper battery
  // from 108 to 41 (Pioneer) and 76 to 34 (25 cm), and lost 3 and 5 Table 5 runs.
  double friend_clearance_m = 0.0;

  // With radio.obstacle_broadcast: a friend's obstacle message holds this long (a robot that
  // evades repeats it every control tick). Meanwhile the follower looks far ahead (the high
  // aheadbuffer) and does not close in on its friend.
  double friend_obstacle_hold_s = 1.0;

  // Search for a friend not in view.
  double search_pan_reached_rad = deg_to_rad(3.0);  // the sweep turns back this near its limit
  double search_turn_rad_s = 0.8;                   // body turn rate after a fruitless pan sweep
  // A friend lost after it was followed is looked for where its last velocity has carried it
  // since it was last seen (its estimate moves on), for this long, driving at chase_speed along
  // directions the laser shows free for chase_clearance. (Looked for where it was last seen, the
  // line at wall2 went back to the wall's start and spun there for 13 s; 10 seeds, Pioneer: 170
  // -> 173 runs successful, the obstacle field 7 -> 10 of 10.)
  double chase_lost_friend_s = 20.0;
  // ... unless that velocity points back against the formation's (the follower's own, low-pass
  // filtered over this time constant while it held its spot): then along the formation's. A
  // friend going back round an obstacle's end comes forward again; chasing it backward for 20 s
  // lost the line at wall2 (0: always the friend's velocity). Table 5, Pioneer, seeds 1-30 and
  // 31-60: 163 -> 166 and 154 -> 158 of 180; 25 cm robot, seeds 1-30: 169 -> 169.
  double chase_formation_filter_s = 3.0;
  // Of the ways round what blocks the chase, those within this of the nearest to the target's
  // direction count as near, and the one nearest the formation's velocity is taken. (Behind
  // wall2, facing the wall with the friend's estimate beyond it, the two ways along the wall are
  // equally near and the follower took the one back; with this, seeds 1-30 and 31-60: 166 -> 165
  // and 158 -> 169, the line at wall2 36 -> 46 of 60; 25 cm robot 169 -> 169.)
  double chase_tie_rad = deg_to_rad(30.0);
  // A way round, chosen because the target's direction is blocked within 20 deg of the laser's
  // view's edge, is held this long (0: chosen anew every tick). There the target's direction
  // (out of view: turn toward it) and the way round (in view, blocked: go round) took turns tick
  // by tick and the follower stood, beside wall2 for up to 15 s. Table 5 over seeds 1-60: the
  // Pioneer 342 -> 351 of 360 (the line at wall2 47 -> 58), the 25 cm robot 335 -> 336. Held
  // wherever the target is in view instead: the Pioneer 350, its obstacle field 59 -> 55.
  double chase_commit_s = 2.0;
  double chase_speed_m_s = 0.3;
  double chase_clearance_m = 1.0;
  double chase_arrival_frac = 0.5;                       // of d_desired: got there
  double chase_drive_half_angle_rad = deg_to_rad(30.0);  // drive only once facing this well
  // Hemmed in (laser within chase_backoff_m over +-chase_backoff_half_angle): back off.
  double chase_backoff_m = 0.3;
  double chase_backoff_half_angle_rad = deg_to_rad(60.0);
  double chase_reverse_frac = 0.5;        // backing off at this fraction of chase_speed
  double chase_reverse_turn_rad_s = 0.3;  // ... turning toward the target at this rate

  // Steering to the spot.
  double steer_min_command_m_s = 0.02;      // below: hold the friend's heading
  double backup_max_spot_distance_m = 0.6;  // a spot behind but this close: back up, don't turn
  double detour_min_spot_distance_m = 0.3;  // detours around obstacles only this far from the spot
  // A detour's speed: the correction's component along the free direction, scaled by how well
  // the body faces the correction, but at least that component scaled by how well it faces the
  // free direction, up to this. (Beside a wall whose end it had to pass first, a follower whose
  // correction pointed into the wall crawled at 0.01 m/s for 16 s. 10 seeds: Pioneer 176 -> 178
  // runs successful (the line at wall1 7 -> 9), 25 cm 173 -> 176 (the line at wall1 5 -> 6, the
  // diamond 8 -> 10, its ft2(2) 14.4 -> 10.8 m); with no floor, up to chase_speed_m_s, the
  // obstacle field and the 25 cm wedge lost runs.)
  double detour_speed_floor_m_s = 0.15;
  double free_path_side_margin_m = 0.05;  // a free direction is half the width + this wide
  double free_direction_step_rad = deg_to_rad(5.0);  // directions tried across the laser's view
  double in_place_tolerance_frac = 0.1;  // "in place": within this fraction of d of the spot
  bool dead_zone = false;     // hold still laterally near the correct spot (paper's remedy)
  double dead_zone_m = 0.05;  // radius of the dead zone around the spot

  // Look-ahead (the paper's aheadbuffer): the box of the coming motion is widened by robot-size
  // on each side and by aheadbuffer in front. High aheadbuffer = this factor * robot-size * N
  // (a larger formation looks further ahead).
  double aheadbuffer_high_factor = 0.6;
  // Low aheadbuffer. The paper sets it to robot-size (its robots were 25 cm at 0.7 m spacing);
  // a 44 cm Pioneer at the same spacing would then see its neighbours as obstacles, so half.
  double aheadbuffer_low_factor = 0.5;
  double out_of_place_long_s = 5.0;  // "out of place for long" after this many seconds
  // A friend within this of straight ahead +-90 deg has robots in front of it: low aheadbuffer.
  double in_front_margin_rad = deg_to_rad(1.0);
  double lookahead_horizon_s = 0.5;       // the motion box covers this much of the commanded motion
  double lookahead_side_margin_m = 0.05;  // beyond half the robot's width on each side
  double k_avoid = 1.2;                   // rad/s of rspeed per unit of proximity in the box
  double lookahead_slowdown = 0.8;        // tspeed x (1 - this x proximity)
  // The conductor's box widens by the formation's lateral extent only this far ahead of its
  // front (robots forming up beside it are not obstacles), over the spots that trail it by more
  // than widening_behind_frac * d.
  double lookahead_widening_from_m = 0.6;
  double widening_behind_frac = 0.5;

  // Last resorts: no forward motion with a sonar echo closer than sonar_stop_m among the
  // transducers within +-sonar_stop_half_angle, or a laser range below min_clearance_m within
  // +-min_clearance_half_angle, or a laser hit closer than that ahead of the laser (along the
  // heading) within the chassis' width plus min_clearance_side_margin on each side.
  double sonar_stop_m = 0.15;
  double sonar_stop_half_angle_rad = deg_to_rad(35.0);
  double min_clearance_m = 0.12;
  double min_clearance_half_angle_rad = deg_to_rad(20.0);
  double min_clearance_side_margin_m = 0.03;
  // ... and no turn that would, on the commanded arc within a control period, bring the chassis
  // closer than this to a laser hit it closes on: the turn slowed (down to none) until it does
  // not (0: off).
  double turn_clearance_margin_m = 0.04;
  // A follower out of place with its friend in view (or its turn cut by the turn clearance in
  // the last second) that has moved less than stuck_move_m and turned less than stuck_turn in
  // stuck_after_s (two robots face to face, each turning back and forth between the ways round
  // the other) backs off for stuck_backoff_s at chase_reverse_frac * chase_speed, turning as it
  // would, unless a sonar within sonar_stop_half_angle of straight behind has an echo closer than
  // sonar_stop_m (0: never).
  double stuck_after_s = 3.0;
  double stuck_move_m = 0.05;
  double stuck_turn_rad = deg_to_rad(30.0);
  double stuck_backoff_s = 1.0;

  RegainDef regain;  // the `controller.regain` map
};

}  // namespace formsim
