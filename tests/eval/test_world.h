#pragma once
// Loading the project's worlds in tests, and one GL context per test process.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/diagnostics.h"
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

}  // namespace formsim::testing
