#pragma once
// The io tests' world files (tests/io/data/) and what loading a bad one reports.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "io/world_loader.h"

namespace formsim::io {

inline std::string data(const std::string& rel) {
  return std::string(FORMSIM_SOURCE_DIR) + "/tests/io/data/" + rel;
}

// Loads a world that must fail and returns its diagnostics, one per line.
inline std::string errors_of(const std::string& rel,
                             const std::vector<std::string>& overrides = {}) {
  Diagnostics diags;
  const auto w = load_world(data(rel), overrides, diags);
  EXPECT_FALSE(w.has_value()) << rel;
  EXPECT_FALSE(diags.ok()) << rel;
  return diags.format_all();
}

}  // namespace formsim::io
