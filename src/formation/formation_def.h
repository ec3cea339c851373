#pragma once
// A formation's chain of friendships as data (held by the world model, read by the controller and
// the evaluation): per
// chain position j (1 = next to the conductor) the camangle at which a robot sees its friend.
// Centred formations have the conductor at the middle id, with a left cadre (lower ids) and a
// right cadre (higher ids); non-centred ones (the column) have it at the lowest id and only a
// right cadre. When a cadre is longer than its list, the list's last entry repeats.
#include <optional>
#include <string>
#include <vector>

namespace formsim::formation {

// The distance a robot keeps to its friend unless the world sets formation.d_desired_m (the
// paper's robots kept 0.7 m).
inline constexpr double kDefaultDesiredDistance_m = 0.7;

struct FormationDef {
  std::string name;
  bool centred = true;
  std::vector<double> left_camangle_rad;
  std::vector<double> right_camangle_rad;
};

// Why `def` cannot be a formation, or nullopt if it can: the chain must fold forward, i.e. no
// robot may look behind it for its friend (every |camangle| <= 90 deg); non-centred formations
// have no left cadre; every cadre that can be populated has at least one camangle.
std::optional<std::string> formation_def_problem(const FormationDef& def);

}  // namespace formsim::formation
