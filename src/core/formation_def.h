#pragma once
// A formation's chain of friendships as data (shared by the world model and the controller): per
// chain position j (1 = next to the conductor) the camangle at which a robot sees its friend.
// Centred formations have the conductor at the middle id, with a left cadre (lower ids) and a
// right cadre (higher ids); non-centred ones (the column) have it at the lowest id and only a
// right cadre. When a cadre is longer than its list, the list's last entry repeats.
#include <string>
#include <vector>

namespace formsim {

struct FormationDef {
  std::string name;
  bool centred = true;
  std::vector<double> left_camangle_rad;
  std::vector<double> right_camangle_rad;
};

}  // namespace formsim
