#include "formation/chain.h"

#include <algorithm>

namespace formsim::formation {
namespace {

double camangle_at(const std::vector<double>& list, int j) {
  if (list.empty()) return 0.0;
  return list[static_cast<std::size_t>(std::min<int>(j, static_cast<int>(list.size())) - 1)];
}

}  // namespace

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

}  // namespace formsim::formation
