#pragma once
// Loading the project's worlds in tests, one GL context per test process, and the built-in
// controller's state.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "control/fredslund_mataric.h"
#include "core/diagnostics.h"
#include "eval/robot_runtime.h"
#include "io/world_loader.h"
#include "render/renderer.h"

namespace formsim::testing {

inline model::World load_project_world(const std::string& relative,
                                       const std::vector<std::string>& overrides = {}) {
  Diagnostics d;
  auto w = io::load_world(std::string(FORMSIM_SOURCE_DIR) + "/" + relative, overrides, d);
  if (!w) ADD_FAILURE() << d.format_all();
  return w ? *w : model::World{};
}

inline render::GlContext& gl_context() {
  static auto ctx = render::GlContext::create(render::EglPlatform::automatic);
  return *ctx;
}

// The built-in controller's state of a robot that runs it (tests of the built-in behaviour).
inline const control::ControllerState& fm_state(const eval::RobotRuntime& r) {
  return dynamic_cast<const control::FredslundMataric&>(*r.controller).state();
}

}  // namespace formsim::testing
