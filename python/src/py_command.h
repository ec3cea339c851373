#pragma once
// What the Python side shares between the extension (_formsim) and the bridge plugin: the
// Command a Python controller returns (formsim.Command: a Command plus the telemetry it may
// report with it), and how a Python exception becomes a one-line formsim error.
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <vector>

#include "formsim/command.h"
#include "formsim/telemetry.h"

namespace formsim::python {

struct PyCommand {
  double tspeed_m_s = 0.0;
  double rspeed_rad_s = 0.0;
  double pan_rad = 0.0;
  std::optional<double> pan_rate_rad_s;  // set: velocity mode
  std::vector<int> watch;
  bool heartbeat = false;
  std::optional<std::string> conductor_formation;  // set: announce it as the conductor
  // Telemetry (what the controller believes); unset: formsim's defaults.
  std::optional<int> friend_id;
  std::optional<bool> conductor;  // unset: true when it announces a formation
  std::optional<double> camangle_rad;
};

inline Command to_command(const PyCommand& c, int robot_id) {
  Command out;
  out.tspeed_m_s = c.tspeed_m_s;
  out.rspeed_rad_s = c.rspeed_rad_s;
  out.pan_target_rad = c.pan_rad;
  out.pan_rate_rad_s = c.pan_rate_rad_s;
  out.watch_ids = c.watch;
  out.outbox.heartbeat = c.heartbeat;
  if (c.conductor_formation)
    out.outbox.conductor = ConductorMessage{robot_id, *c.conductor_formation};
  return out;
}

inline void to_telemetry(const PyCommand& c, Telemetry& t) {
  t.conductor = c.conductor.value_or(c.conductor_formation.has_value());
  if (c.friend_id) t.friend_id = *c.friend_id;
  if (c.camangle_rad) t.camangle_rad = *c.camangle_rad;
  t.watch_ids = c.watch;
}

// "ValueError: message (file.py:12)": the exception's last line and where the user's code
// raised it (formsim/_plugin.py's describe). Call with the GIL held.
inline std::string describe(const pybind11::error_already_set& e) {
  namespace py = pybind11;
  try {
    return py::module_::import("formsim._plugin")
        .attr("describe")(e.value(), e.trace())
        .cast<std::string>();
  } catch (const std::exception&) {
    return e.what();  // it could not be described: pybind11's own text
  }
}

}  // namespace formsim::python
