#pragma once
// What a trial shows of its control ticks to whoever records them (formsim run --record,
// record/recording.h): the controllers' inputs and outputs, never the simulation's state.
#include <functional>
#include <vector>

#include "formsim/command.h"
#include "formsim/observation.h"
#include "formsim/robot_geometry.h"
#include "formsim/telemetry.h"

namespace formsim::eval {

// One live robot at a control point, after its Command was given.
struct RobotControl {
  const formsim::Observation* observation = nullptr;
  const formsim::Command* command = nullptr;
  const formsim::Telemetry* telemetry = nullptr;  // as the harness keeps it (watch_ids filled)
  bool external = false;  // the Command came from the caller, not the robot's controller
};

struct ControlTap {
  // A robot's controller was made: at the start (t_s 0) or when an event added the robot.
  std::function<void(int id, double t_s, const formsim::RobotGeometry& geometry)> robot_added;
  // Every control tick, the live robots in robot index order.
  std::function<void(double t_s, const std::vector<RobotControl>& robots)> tick;
};

}  // namespace formsim::eval
