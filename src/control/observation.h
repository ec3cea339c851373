#pragma once
// What a robot's controller sees in one control tick, and what it commands: the public API's
// types (formsim/observation.h, formsim/command.h), under the names the controller code uses.
#include "formsim/command.h"
#include "formsim/observation.h"

namespace formsim::control {

using formsim::CameraIntrinsics;
using formsim::Command;
using formsim::ConductorMessage;
using formsim::Heartbeat;
using formsim::Inbox;
using formsim::Observation;
using formsim::ObstacleMessage;
using formsim::OperatorOrders;
using formsim::Outbox;

}  // namespace formsim::control
