#pragma once
// A robot's controller or detector from outside formsim, as the world names it
// (`controller.robots.ID` / `detector.robots.ID`, or `formsim run --controller`): a shared
// library with formsim's C ABI (formsim/plugin.h), or a Python file whose class has step(obs).
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/diagnostics.h"

namespace formsim::model {

struct PluginRef {
  enum class Kind { shared_library, python };
  Kind kind = Kind::shared_library;
  std::filesystem::path path;  // absolute (the loader resolves it against the world file's folder)
  std::vector<std::pair<std::string, std::string>> params;  // `params`, in file order
  SourceLocation where;  // the key that named it, for located errors when it cannot be loaded
};

}  // namespace formsim::model
