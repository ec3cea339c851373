#pragma once
// Built-in formations and the chain of friendships they induce for a set of live ids.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/formation_def.h"

namespace formsim::control {

// line, column, diamond, wedge, circle for n robots (n >= 1; n = 1 is a lone conductor);
// nullopt for an unknown name. The camangle lists depend on n (diamond and circle) and hold
// exactly one entry per populated chain position (at least one per cadre), so they are meant
// for n robots: look the formation up again when N changes.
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

}  // namespace formsim::control
