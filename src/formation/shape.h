#pragma once
// The shape a chain stands in: desired spots, immediate neighbours (the paper's Definition 1)
// and the rule that keeps a formation's spots apart.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "formation/chain.h"
#include "formation/formation_def.h"

namespace formsim::formation {

// Desired positions (B origins) in the conductor's frame, same order as `slots`, for spacing d.
struct Spot {
  double x_m, y_m;
};
std::vector<Spot> desired_spots(const std::vector<ChainSlot>& slots, double d_m);

// Why `def` cannot be a formation of n robots at spacing d_m, or nullopt if it can:
// formation_def_problem(def), and no two desired spots (ids 0..n-1) closer than 0.5 * d_m.
std::optional<std::string> formation_problem(const FormationDef& def, int n, double d_m);

// Immediate neighbours in the shape (Definition 1 of the paper): the pairs of robots whose
// desired spots are d_m apart within rel_tol * d_m. Each pair is (lower id, higher id); the list
// is sorted ascending.
std::vector<std::pair<int, int>> shape_neighbours(const std::vector<ChainSlot>& slots, double d_m,
                                                  double rel_tol = 0.01);
std::vector<std::pair<int, int>> shape_neighbours(const FormationDef& def,
                                                  const std::vector<int>& live_ids, double d_m,
                                                  double rel_tol = 0.01);

}  // namespace formsim::formation
