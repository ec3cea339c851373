#pragma once
// Built-in formations and the chain of friendships they induce for a set of live ids.
#include <optional>
#include <string>
#include <vector>

#include "core/formation_def.h"

namespace formsim::control {

// line, column, diamond, wedge, circle for n robots; nullopt for an unknown name.
std::optional<FormationDef> builtin_formation(const std::string& name, int n);

// One robot's place in the chain.
struct ChainSlot {
  int id = 0;
  bool conductor = false;
  int friend_id = -1;         // -1 for the conductor
  int position = 0;           // 0 conductor, -j j-th of the left cadre, +j j-th of the right
  double camangle_rad = 0.0;  // bearing at which the friend should be seen (CCW positive)
};

// live_ids must be sorted ascending and unique. The conductor is the robot with
// lessThanMe = floor(N/2) for centred formations, lessThanMe = 0 otherwise.
std::vector<ChainSlot> assign_chain(const FormationDef& formation,
                                    const std::vector<int>& live_ids);

// Desired positions (B origins) in the conductor's frame, same order as `slots`, for spacing d.
struct Spot {
  double x_m, y_m;
};
std::vector<Spot> desired_spots(const std::vector<ChainSlot>& slots, double d_m);

}  // namespace formsim::control
