#pragma once
// What a controller reports about itself: the public API's Telemetry (formsim/telemetry.h).
#include "formsim/telemetry.h"

namespace formsim::control {

using ControllerTelemetry = formsim::Telemetry;

}  // namespace formsim::control
