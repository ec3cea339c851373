#pragma once
// The chain of friendships a formation induces for a set of live ids.
#include <vector>

#include "formation/formation_def.h"

namespace formsim::formation {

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

}  // namespace formsim::formation
