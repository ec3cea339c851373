#pragma once
// The control tick of every live robot, in two halves around the moment a caller from outside
// may act (formsim::Trial::step): first the radio delivers what is due and each live robot gets
// an Observation of its latest sensor readings and its inbox; then each gets a Command (the
// caller's, or its controller's), which goes to the motors, the pan unit and the radio. The radio
// is no scheduled sensor: messages leave and arrive on control ticks (the loader keeps the radio
// rates at or below the controller's).
#include <optional>
#include <vector>

#include "control/observation.h"
#include "core/body_geometry.h"
#include "core/pinhole.h"
#include "eval/radio.h"
#include "eval/robot_runtime.h"
#include "model/world.h"
#include "sim/physics_world.h"

namespace formsim::eval {

// out[i]: robot index i's observation (live robots only; the others' are left as they were).
// `orders` are heard by every robot this tick.
// What a robot observes of its own model (formsim/robot_geometry.h), derived once per trial.
formsim::RobotGeometry robot_geometry(const BodyGeometry& body);

void observe_robots(const model::World& world, const Intrinsics& intrinsics,
                    const formsim::RobotGeometry& geometry, const control::OperatorOrders& orders,
                    const sim::PhysicsWorld& physics, RadioChannel& radio,
                    const std::vector<RobotRuntime>& robots,
                    std::vector<control::Observation>& out);

// external[i], when set, is robot index i's Command this tick (its controller is not asked and
// it reports default telemetry); `external` may be shorter than `robots`. Throws formsim::Error
// naming the robot when a controller throws.
void command_robots(const std::vector<control::Observation>& observations,
                    const std::vector<std::optional<control::Command>>& external,
                    sim::PhysicsWorld& physics, RadioChannel& radio,
                    std::vector<RobotRuntime>& robots);

}  // namespace formsim::eval
