#pragma once
// The pan unit of the camera head (Player's ptz interface), as the world's `camera` section sets
// it: the limits (`camera.pan_max_deg`, `camera.pan_speed_max_deg_s`) and the servo
// (`camera.ptz.*`). One plain-data struct with its defaults, held by the camera spec and read by
// the simulated unit (sim/ptz_unit.h) and by the controller, which commands it.
#include "core/math.h"

namespace formsim {

// What the controller commands: a pan position, or a pan velocity.
enum class PtzMode { position, velocity };

struct PtzDef {
  double pan_max_rad = deg_to_rad(100.0);         // hard limits either side of straight ahead
  double pan_speed_max_rad_s = deg_to_rad(80.0);  // the Sony EVI-D30's slew rate
  PtzMode mode = PtzMode::position;
  double accel_max_rad_s2 = 0.0;          // 0: the speed changes instantly
  double command_latency_s = 0.0;         // a command takes effect this long after it is sent
  double encoder_resolution_rad = 0.0;    // 0: exact encoder
  double backlash_rad = 0.0;              // dead band between the encoder and the head on reversal
  double k_velocity_rad_s_per_rad = 4.0;  // velocity mode: the controller's pan-rate gain
};

}  // namespace formsim
