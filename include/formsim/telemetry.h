#pragma once
// What a controller reports about itself beside its Command, for logs, scoring and the harness:
// all of it is the controller's own belief (from radio, camera and laser), not ground truth. The
// harness reads this and the Command, never a controller's state. A controller that reports
// nothing leaves the defaults: no friend, not the conductor (the trajectory shows -1 and 0, and
// no perception rows are scored for it).
#include <vector>

namespace formsim {

struct Telemetry {
  bool conductor = false;     // it believes it leads the formation
  int friend_id = -1;         // the robot it keeps in place against; -1 for none
  double camangle_rad = 0.0;  // bearing at which it wants its friend (CCW positive, from B)
  // The marker ids it looks for in the next camera frame, in the order it asks for them (the
  // Command's watch_ids, or its friend when the Command names none).
  std::vector<int> watch_ids;
  bool obstacle_ahead = false;      // its look-ahead saw something in its path this tick
  double aheadbuffer_m = 0.0;       // the aheadbuffer it used this tick
  bool friend_seen = false;         // its friend was measured in the last frame
  double friend_range_m = 0.0;      // last measured distance to the friend (B origins)
  double friend_bearing_rad = 0.0;  // last measured bearing of the friend from B
};

}  // namespace formsim
