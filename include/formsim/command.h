#pragma once
// A controller's output for one control tick: wheel speeds, the pan unit, what to look for in
// the next frame and what to send on the radio. Units and frames as in observation.h.
#include <optional>
#include <vector>

#include "formsim/radio.h"

namespace formsim {

struct Command {
  double tspeed_m_s = 0.0;    // forward speed of B
  double rspeed_rad_s = 0.0;  // yaw rate of B, CCW positive
  double pan_target_rad = 0.0;
  std::optional<double> pan_rate_rad_s;  // set: the pan unit runs in velocity mode instead
  std::vector<int> watch_ids;            // marker colours (robot ids) to find in the next frame
  Outbox outbox;
};

}  // namespace formsim
