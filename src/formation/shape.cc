#include "formation/shape.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace formsim::formation {

std::vector<Spot> desired_spots(const std::vector<ChainSlot>& slots, double d_m) {
  // Walk outward from the conductor: a robot sits at -d * (cos, sin)(camangle) from its friend
  // (all robots share the conductor's heading once in formation).
  std::map<int, Spot> by_id;
  std::vector<const ChainSlot*> order;
  for (const auto& s : slots) order.push_back(&s);
  std::stable_sort(order.begin(), order.end(), [](const ChainSlot* a, const ChainSlot* b) {
    return std::abs(a->position) < std::abs(b->position);
  });
  for (const ChainSlot* s : order) {
    if (s->conductor) {
      by_id[s->id] = {0.0, 0.0};
      continue;
    }
    const Spot f = by_id.at(s->friend_id);
    by_id[s->id] = {f.x_m - d_m * std::cos(s->camangle_rad),
                    f.y_m - d_m * std::sin(s->camangle_rad)};
  }
  std::vector<Spot> out;
  for (const auto& s : slots) out.push_back(by_id.at(s.id));
  return out;
}

std::optional<std::string> formation_problem(const FormationDef& def, int n, double d_m) {
  if (auto p = formation_def_problem(def)) return p;
  if (n < 0)
    return "a formation needs a non-negative number of robots (got " + std::to_string(n) + ")";
  if (!(d_m > 0.0)) return "the inter-robot distance must be positive";
  std::vector<int> ids(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) ids[static_cast<std::size_t>(i)] = i;
  const auto slots = assign_chain(def, ids);
  const auto spots = desired_spots(slots, d_m);
  for (std::size_t i = 0; i < spots.size(); ++i) {
    for (std::size_t j = i + 1; j < spots.size(); ++j) {
      const double dist = std::hypot(spots[i].x_m - spots[j].x_m, spots[i].y_m - spots[j].y_m);
      if (dist < 0.5 * d_m) {
        return "with " + std::to_string(n) + " robots, chain positions " +
               std::to_string(slots[i].position) + " and " + std::to_string(slots[j].position) +
               " would stand " + std::to_string(dist) +
               " m apart (less than half of d = " + std::to_string(d_m) + " m)";
      }
    }
  }
  return std::nullopt;
}

std::vector<std::pair<int, int>> shape_neighbours(const std::vector<ChainSlot>& slots, double d_m,
                                                  double rel_tol) {
  const auto spots = desired_spots(slots, d_m);
  std::vector<std::pair<int, int>> out;
  for (std::size_t i = 0; i < spots.size(); ++i) {
    for (std::size_t j = i + 1; j < spots.size(); ++j) {
      const double dist = std::hypot(spots[i].x_m - spots[j].x_m, spots[i].y_m - spots[j].y_m);
      if (std::abs(dist - d_m) <= rel_tol * d_m)
        out.emplace_back(std::min(slots[i].id, slots[j].id), std::max(slots[i].id, slots[j].id));
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::pair<int, int>> shape_neighbours(const FormationDef& def,
                                                  const std::vector<int>& live_ids, double d_m,
                                                  double rel_tol) {
  return shape_neighbours(assign_chain(def, live_ids), d_m, rel_tol);
}

}  // namespace formsim::formation
