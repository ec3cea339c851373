#include "formation/library.h"

#include "formation/builtin.h"

namespace formsim::formation {

std::optional<FormationDef> FormationLibrary::lookup(const std::string& name, int n) const {
  for (const auto& f : custom)
    if (f.name == name) return f;
  return builtin_formation(name, n);
}

}  // namespace formsim::formation
