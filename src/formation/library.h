#pragma once
// Formation names -> definitions: a world's custom formations, then the built-ins.
#include <optional>
#include <string>
#include <vector>

#include "formation/formation_def.h"

namespace formsim::formation {

struct FormationLibrary {
  std::vector<FormationDef> custom;  // looked up before the built-ins, so a name may shadow one
  // nullopt for an unknown name.
  std::optional<FormationDef> lookup(const std::string& name, int n) const;
};

}  // namespace formsim::formation
