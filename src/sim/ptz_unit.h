#pragma once
// The pan axis of a PTZ camera head (a Sony EVI-D30 as Player drives it): commands arrive after a
// latency, the motor slews with limited speed and acceleration between hard limits, the head
// follows the motor through the gear play, and the controller reads a quantised motor-side
// encoder. Pure arithmetic, stepped at the physics rate by PhysicsWorld.
//
// Model:
//  - The motor angle is what the servo controls and what the encoder reads (the EVI-D30 reports
//    its motor position). The head (what the camera sees) sits within +-backlash/2 of the motor
//    and moves only when the motor pushes it: moving up, head = motor - backlash/2; after a
//    reversal the motor crosses the whole play (backlash_rad) before the head moves again. So in
//    position mode the encoder settles on the target while the head stops backlash/2 short of it,
//    on the side it came from. The head starts centred in the play (head = motor).
//  - Speed limit pan_speed_max_rad_s, acceleration limit accel_max_rad_s2 (0: the speed changes
//    instantly), hard limits +-pan_max_rad on the motor (the head stays within them too); hitting
//    a limit stops the motor there with rate 0.
//  - Position mode with an acceleration limit is discrete bang-bang: the speed is capped by the
//    largest speed from which decelerating by accel*dt per step still stops exactly at the target,
//    so a step response neither overshoots nor exceeds the acceleration limit. Velocity mode
//    brakes the same way before a hard limit. Without an acceleration limit, position mode is the
//    plain slew (a step of at most speed*dt toward the target), with the same arithmetic as the
//    PhysicsWorld PTZ before this class existed.
#include <vector>

#include "model/world.h"

namespace formsim::sim {

struct PanCommand {
  PtzMode mode = PtzMode::position;
  // position: target pan (rad, relative to B's x axis, CCW positive; clamped to +-pan_max);
  // velocity: pan rate (rad/s, clamped to +-pan_speed_max).
  double value = 0.0;
};

class PtzUnit {
 public:
  explicit PtzUnit(const model::CameraSpec& camera, double initial_pan_rad = 0.0);

  // Sent at t_s; takes effect at the first step that starts at or after t_s + command_latency_s
  // (1 ns tolerance for the rounding of step times). Of several commands due by a step, the one
  // due last (for equal due times, the one sent last) wins. The unit starts in position mode
  // holding initial_pan_rad.
  void command(const PanCommand& c, double t_s);
  // Advances the unit from t_s to t_s + dt_s (applies the commands due at t_s first).
  void step(double t_s, double dt_s);
  // Stops where it is, at once (a dead unit): drops pending commands, holds the current motor
  // angle in position mode, rates zero.
  void halt();

  double pan_rad() const { return head_rad_; }  // true head angle (what the camera sees)
  double pan_rate_rad_s() const { return head_rate_rad_s_; }  // true head rate over the last step
  double motor_rad() const { return motor_rad_; }             // motor-side angle, unquantised
  // What the controller reads: the motor angle rounded to the nearest multiple of
  // encoder_resolution_rad (exact when 0).
  double encoder_rad() const;

 private:
  struct Pending {
    double due_s;
    PanCommand command;
  };
  void apply_due(double t_s);
  // The largest speed from which braking by accel*dt per step stops within distance_rad.
  double stopping_speed_rad_s(double distance_rad, double dt_s) const;

  double pan_max_rad_;
  double speed_max_rad_s_;
  PtzDef spec_;

  std::vector<Pending> pending_;  // sorted by due time, stable
  PanCommand active_;
  double motor_rad_ = 0.0;
  double motor_rate_rad_s_ = 0.0;  // the motor's speed state (feeds the acceleration limit)
  double head_rad_ = 0.0;
  double head_rate_rad_s_ = 0.0;
};

}  // namespace formsim::sim
