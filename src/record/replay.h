#pragma once
// Open-loop replay of a recording: every recorded Observation goes, in order, to a controller
// made for its robot (when the recording says the robot was added), and the Command and
// Telemetry it answers are compared bit for bit with the recorded ones. The same controllers and
// parameters give the same bytes (a regression check of a controller change); another
// controller shows where, and how, it decides differently on the same observations.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "formsim/controller.h"
#include "record/recording.h"

namespace formsim::record {

// A controller for robot `id`, created at simulated time `t_s` (0 at the start, or the time an
// event added it).
using ControllerFactory = std::function<std::unique_ptr<Controller>(int id, double t_s)>;

struct Difference {
  double t_s = 0.0;
  int robot_id = 0;
  std::string field;     // e.g. "command.tspeed_m_s", "telemetry.friend_id"
  std::string recorded;  // the values, exactly (%.17g for numbers)
  std::string replayed;
};

struct ReplayResult {
  std::uint64_t steps = 0;                  // robot steps replayed
  std::uint64_t external_steps = 0;         // steps whose Command came from a caller: not compared
  std::uint64_t command_differences = 0;    // steps whose Command differs in any field
  std::uint64_t telemetry_differences = 0;  // steps whose Telemetry differs in any field
  std::vector<Difference> first;            // the first differences, in order (at most 20)
  bool same() const { return command_differences == 0 && telemetry_differences == 0; }
};

// Throws formsim::Error naming the robot and time when a controller throws.
ReplayResult replay(const Recording& recording, const ControllerFactory& make_controller);

}  // namespace formsim::record
