#pragma once
// The built-in formations of the paper (line, column, diamond, wedge) and the circle.
#include <optional>
#include <string>
#include <vector>

#include "formation/formation_def.h"

namespace formsim::formation {

// line, column, diamond, wedge, circle for n robots (n >= 1; n = 1 is a lone conductor);
// nullopt for an unknown name. The camangle lists depend on n (diamond and circle) and hold
// exactly one entry per populated chain position (at least one per cadre), so they are meant
// for n robots: look the formation up again when N changes.
std::optional<FormationDef> builtin_formation(const std::string& name, int n);

// The names builtin_formation knows, in the order error messages list them.
const std::vector<std::string>& builtin_formation_names();

}  // namespace formsim::formation
