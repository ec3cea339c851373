#pragma once
// What a trial derives from the world for its subsystems: the controller's parameters and the
// formations (the world's custom ones first, then the built-ins).
#include <string>

#include "control/controller.h"
#include "formation/formation_def.h"
#include "model/world.h"

namespace formsim::eval {

// Controller parameters derived from the world (and its robot model).
control::ControllerParams controller_params_for(const model::World& world);

// The formation `name` for n robots (the world's custom formations first, then the built-ins).
formation::FormationDef formation_for(const model::World& world, const std::string& name, int n);

}  // namespace formsim::eval
