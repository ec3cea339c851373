#pragma once
// Benchmarks use the project's own world files, so a benchmark scene is also a test scene.
#include <cstdlib>
#include <iostream>
#include <string>

#include "core/diagnostics.h"
#include "io/world_loader.h"

namespace formsim::bench {

inline model::World load(const std::string& relative, const std::vector<std::string>& sets = {}) {
  Diagnostics d;
  auto w = io::load_world(std::string(FORMSIM_SOURCE_DIR) + "/" + relative, sets, d);
  if (!w) {
    std::cerr << d.format_all();
    std::exit(2);
  }
  return *w;
}

}  // namespace formsim::bench
