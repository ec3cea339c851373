#include "formation/formation_def.h"

#include <cmath>

#include "core/math.h"

namespace formsim::formation {

std::optional<std::string> formation_def_problem(const FormationDef& def) {
  if (def.right_camangle_rad.empty()) return "the right cadre has no camangles";
  if (def.centred && def.left_camangle_rad.empty()) return "the left cadre has no camangles";
  if (!def.centred && !def.left_camangle_rad.empty())
    return "a non-centred formation has no left cadre";
  // A small tolerance so that exactly +-90 deg written in degrees passes.
  constexpr double kLimit = kPi / 2 + 1e-9;
  auto check = [&](const std::vector<double>& list,
                   const char* side) -> std::optional<std::string> {
    for (std::size_t j = 0; j < list.size(); ++j) {
      if (std::abs(list[j]) > kLimit) {
        return std::string(side) + " cadre position " + std::to_string(j + 1) +
               " looks behind it (camangle " + std::to_string(rad_to_deg(list[j])) +
               " deg; the chain must fold forward, |camangle| <= 90 deg)";
      }
    }
    return std::nullopt;
  };
  if (auto p = check(def.left_camangle_rad, "left")) return p;
  return check(def.right_camangle_rad, "right");
}

}  // namespace formsim::formation
