#pragma once
// The paper's state module WhatDoIKnow and the two listener behaviours that maintain it from the
// radio: channelNListener (heartbeats -> N, live ids, lessThanMe, conductor promotion/demotion,
// friend) and channelCListener (conductor messages -> formation switch -> camangle).
#include <map>
#include <string>
#include <vector>

#include "control/observation.h"
#include "formation/chain.h"
#include "formation/library.h"

namespace formsim::control {

struct WhatDoIKnow {
  int my_id = 0;
  std::map<int, double> last_heard_s;  // other robots' ids -> time of their last heartbeat
  int n = 1;                           // live robots, me included
  int less_than_me = 0;                // live ids lower than mine
  std::string formation;               // current formation's name
  formation::ChainSlot slot;           // my place: conductor?, friend, camangle
  double conductor_speed_m_s = 0.0;    // the default speed when I lead
  // Conductor: the heading (odometry frame) to return to after an obstacle.
  bool heading_stored = false;
  double stored_heading_rad = 0.0;
  // Follower: placement history, for the aheadbuffer.
  bool been_in_place = false;
  double out_of_place_since_s = 0.0;
  bool in_place = false;
  double listening_until_s = 0.0;  // before this, I have not heard a full heartbeat period
};

// Recomputes n, less_than_me and slot from the live-id table and the formation.
void update_chain(WhatDoIKnow& k, const formation::FormationLibrary& lib);

// The whole chain as this robot knows it (live ids, current formation); empty for an unknown
// formation.
std::vector<formation::ChainSlot> known_chain(const WhatDoIKnow& k,
                                              const formation::FormationLibrary& lib);

// channelNListener: records heartbeats, forgets robots unheard for timeout_s, updates the chain.
// Returns true if my role or friend changed.
bool channel_n_listener(WhatDoIKnow& k, const Inbox& inbox, double t_s, double timeout_s,
                        const formation::FormationLibrary& lib);

// channelCListener: adopts the formation announced by the conductor (the message of the robot
// that is the conductor by my own table wins; any conductor message otherwise). Returns true if
// the formation changed.
bool channel_c_listener(WhatDoIKnow& k, const Inbox& inbox, const formation::FormationLibrary& lib);

}  // namespace formsim::control
