#pragma once
// The control tick of every live robot: the radio delivers what is due, each robot's controller
// gets an Observation of its latest sensor readings and its inbox, and its Command goes to the
// motors, the pan unit and the radio. The radio is no scheduled sensor: messages leave and
// arrive on control ticks (the loader keeps the radio rates at or below the controller's).
#include <vector>

#include "control/controller.h"
#include "core/pinhole.h"
#include "eval/radio.h"
#include "eval/robot_runtime.h"
#include "model/world.h"
#include "sim/physics_world.h"

namespace formsim::eval {

// `orders` are heard by every robot this tick.
void control_robots(const model::World& world, const control::ControllerParams& params,
                    const Intrinsics& intrinsics, const control::OperatorOrders& orders,
                    sim::PhysicsWorld& physics, RadioChannel& radio,
                    std::vector<RobotRuntime>& robots);

}  // namespace formsim::eval
