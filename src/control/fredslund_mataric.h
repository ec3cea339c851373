#pragma once
// The built-in controller as a formsim::Controller: the Fredslund-Mataric behaviour of
// controller.h over its own ControllerState. The trial drives it like any other controller.
#include <string>

#include "control/controller.h"
#include "formsim/controller.h"

namespace formsim::control {

class FredslundMataric final : public formsim::Controller {
 public:
  // `params` must outlive the controller (the trial owns both).
  FredslundMataric(const ControllerParams& params, int my_id, const std::string& formation,
                   double t_s)
      : params_(params), state_(initial_controller_state(params, my_id, formation, t_s)) {}

  Command step(const Observation& obs, Telemetry& telemetry) override {
    return control_step(params_, state_, obs, telemetry);
  }
  Telemetry initial_telemetry() const override { return telemetry_of(state_, Command{}); }

  // For tests and diagnostics of the built-in behaviour only; the harness reads telemetry.
  const ControllerState& state() const { return state_; }

 private:
  const ControllerParams& params_;
  ControllerState state_;
};

}  // namespace formsim::control
