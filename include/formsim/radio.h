#pragma once
// Radio messages (the paper's two channels): heartbeats carry an id, from which every robot
// learns N and the live ids; the conductor's messages carry the current formation.
#include <optional>
#include <string>
#include <vector>

namespace formsim {

struct Heartbeat {
  int from_id = 0;
};
struct ConductorMessage {
  int from_id = 0;
  std::string formation;
};
// What a robot hears at one control tick.
struct Inbox {
  std::vector<Heartbeat> heartbeats;        // sorted by from_id
  std::vector<ConductorMessage> conductor;  // sorted by from_id
};
// What it sends at one control tick.
struct Outbox {
  bool heartbeat = false;
  std::optional<ConductorMessage> conductor;  // sent by a robot that believes it leads
};

}  // namespace formsim
