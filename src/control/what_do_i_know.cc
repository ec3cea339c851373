#include "control/what_do_i_know.h"

#include <algorithm>

namespace formsim::control {

using formation::assign_chain;
using formation::ChainSlot;
using formation::FormationLibrary;

namespace {

std::vector<int> known_ids(const WhatDoIKnow& k) {
  std::vector<int> ids;
  ids.reserve(k.last_heard_s.size() + 1);
  for (const auto& [id, t] : k.last_heard_s) ids.push_back(id);
  ids.push_back(k.my_id);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

}  // namespace

std::vector<ChainSlot> known_chain(const WhatDoIKnow& k, const FormationLibrary& lib) {
  const std::vector<int> ids = known_ids(k);
  const auto def = lib.lookup(k.formation, static_cast<int>(ids.size()));
  if (!def) return {};
  return assign_chain(*def, ids);
}

void update_chain(WhatDoIKnow& k, const FormationLibrary& lib) {
  const std::vector<int> ids = known_ids(k);
  k.n = static_cast<int>(ids.size());
  k.less_than_me =
      static_cast<int>(std::lower_bound(ids.begin(), ids.end(), k.my_id) - ids.begin());
  const auto def = lib.lookup(k.formation, k.n);
  if (!def) return;  // unknown formation announced: keep the old place
  for (const ChainSlot& s : assign_chain(*def, ids))
    if (s.id == k.my_id) k.slot = s;
}

bool channel_n_listener(WhatDoIKnow& k, const Inbox& inbox, double t_s, double timeout_s,
                        const FormationLibrary& lib) {
  for (const Heartbeat& h : inbox.heartbeats)
    if (h.from_id != k.my_id) k.last_heard_s[h.from_id] = t_s;
  std::erase_if(k.last_heard_s, [&](const auto& e) { return t_s - e.second > timeout_s; });
  const ChainSlot before = k.slot;
  update_chain(k, lib);
  return before.conductor != k.slot.conductor || before.friend_id != k.slot.friend_id;
}

bool channel_c_listener(WhatDoIKnow& k, const Inbox& inbox, const FormationLibrary& lib) {
  if (inbox.conductor.empty() || k.slot.conductor) return false;
  std::vector<int> ids;
  for (const auto& [id, t] : k.last_heard_s) ids.push_back(id);
  ids.push_back(k.my_id);
  std::sort(ids.begin(), ids.end());
  // During hand-overs two robots may briefly claim to lead: believe the one that does lead the
  // formation it announces, by my own table of live ids; otherwise the first (lowest id).
  auto leads = [&](const ConductorMessage& m) {
    const auto def = lib.lookup(m.formation, k.n);
    if (!def) return false;
    for (const ChainSlot& s : assign_chain(*def, ids))
      if (s.conductor) return s.id == m.from_id;
    return false;
  };
  const auto it = std::find_if(inbox.conductor.begin(), inbox.conductor.end(), leads);
  const ConductorMessage& chosen = it != inbox.conductor.end() ? *it : inbox.conductor.front();
  if (chosen.formation == k.formation || !lib.lookup(chosen.formation, k.n)) return false;
  k.formation = chosen.formation;
  update_chain(k, lib);
  return true;
}

}  // namespace formsim::control
