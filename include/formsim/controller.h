#pragma once
// A robot's controller: Observation in, Command out, once per control tick. The built-in
// Fredslund-Mataric controller, a plugin (plugin.h) and a Python class are all one of these;
// the trial calls every robot's the same way. A controller sees only its Observation: no world
// pose, no other robot's state (ground_truth.h is for scoring, never handed to a controller).
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "formsim/command.h"
#include "formsim/observation.h"
#include "formsim/telemetry.h"

namespace formsim {

// Key/value parameters from the world file (`controller.robots.ID.params`), in file order.
using PluginParams = std::vector<std::pair<std::string, std::string>>;

class Controller {
 public:
  virtual ~Controller() = default;
  // One control tick. `telemetry` arrives default-constructed: fill in what the controller
  // believes (left empty, its watch_ids become the Command's). An exception fails the trial
  // with its message.
  virtual Command step(const Observation& obs, Telemetry& telemetry) = 0;
  // What it reports before its first step (e.g. the markers to find in the first frame).
  virtual Telemetry initial_telemetry() const { return {}; }
};

}  // namespace formsim
