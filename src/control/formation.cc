#include "control/formation.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/math.h"

namespace formsim::control {
namespace {

double camangle_at(const std::vector<double>& list, int j) {
  if (list.empty()) return 0.0;
  return list[static_cast<std::size_t>(std::min<int>(j, static_cast<int>(list.size())) - 1)];
}

}  // namespace

std::optional<FormationDef> builtin_formation(const std::string& name, int n) {
  const double d90 = deg_to_rad(90.0), d45 = deg_to_rad(45.0);
  if (name == "line") return FormationDef{name, true, {-d90}, {d90}};
  if (name == "column") return FormationDef{name, false, {}, {0.0}};
  if (name == "wedge") return FormationDef{name, true, {-d45}, {d45}};
  if (name == "diamond") {
    // Left cadre: back-left of the conductor, then back-right of that (behind the conductor).
    return FormationDef{name, true, {-d45, d45}, {d45}};
  }
  if (name == "circle") {
    // Regular n-gon with the conductor at the front vertex: the j-th robot of a cadre sees its
    // friend along the polygon edge, turned by (j - 1/2) exterior angles from abeam.
    FormationDef f{name, true, {}, {}};
    const double ext = 2.0 * kPi / std::max(n, 3);
    for (int j = 1; j <= n; ++j) {
      f.left_camangle_rad.push_back(-kPi / 2 + (j - 0.5) * ext);
      f.right_camangle_rad.push_back(kPi / 2 - (j - 0.5) * ext);
    }
    return f;
  }
  return std::nullopt;
}

std::vector<ChainSlot> assign_chain(const FormationDef& formation,
                                    const std::vector<int>& live_ids) {
  const int n = static_cast<int>(live_ids.size());
  std::vector<ChainSlot> slots;
  if (n == 0) return slots;
  const int c = formation.centred ? n / 2 : 0;  // conductor's lessThanMe
  for (int k = 0; k < n; ++k) {
    ChainSlot s;
    s.id = live_ids[static_cast<std::size_t>(k)];
    s.position = k - c;
    s.conductor = (k == c);
    if (k < c) {
      s.friend_id = live_ids[static_cast<std::size_t>(k + 1)];
      s.camangle_rad = camangle_at(formation.left_camangle_rad, c - k);
    } else if (k > c) {
      s.friend_id = live_ids[static_cast<std::size_t>(k - 1)];
      s.camangle_rad = camangle_at(formation.right_camangle_rad, k - c);
    }
    slots.push_back(s);
  }
  return slots;
}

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

}  // namespace formsim::control
