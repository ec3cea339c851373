#pragma once
// Radio messages (the paper's two channels): heartbeats carry an id, from which every robot
// learns N and the live ids; the conductor's messages carry the current formation. A third,
// opt-in, says that a robot is evading an obstacle.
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
// The paper's announced extension (its section 5), on the air only with the world's
// radio.obstacle_broadcast: a robot that meets an obstacle ahead says so, with its id (by which
// its neighbours know who it is) and which way it turns to evade it. No positions: there is no
// shared frame to give them in.
struct ObstacleMessage {
  int from_id = 0;
  int turn_sign = 0;  // +1: it turns left (CCW) to evade, -1: right, 0: it only slows
};
// What a robot hears at one control tick.
struct Inbox {
  std::vector<Heartbeat> heartbeats;        // sorted by from_id
  std::vector<ConductorMessage> conductor;  // sorted by from_id
  std::vector<ObstacleMessage> obstacles;   // sorted by from_id
};
// What it sends at one control tick.
struct Outbox {
  bool heartbeat = false;
  std::optional<ConductorMessage> conductor;  // sent by a robot that believes it leads
  std::optional<ObstacleMessage> obstacle;    // dropped unless radio.obstacle_broadcast
};

}  // namespace formsim
