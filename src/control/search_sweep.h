#pragma once
// The camera's search sweep for a friend not in view (the built-in controller's search).
#include "control/controller.h"

namespace formsim::control {

// The search sweep of the camera between the pan limits, starting on the camangle's side. While
// the body turns in place (`turning`), the camera stays at the limit on the turn's side once it
// gets there, until the turn has brought the blind sector behind (what neither the sweep nor
// the view's half width reaches) round into its view: its leading edge then meets what the turn
// brings round, which a sweep back against the turn would look over again. Then it sweeps on.
// Returns the pan target for this tick.
double sweep_pan(const ControllerParams& p, ControllerState& s, const Observation& obs,
                 double camangle_rad, bool turning);

}  // namespace formsim::control
