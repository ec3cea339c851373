#pragma once
// The runner's radio channel: broadcast heartbeats, conductor messages and (with the world's
// obstacle_broadcast) obstacle messages with loss, latency,
// range and a seeded loss stream per receiver. Deliveries happen at control ticks in a fixed
// order (send time, sender id, kind), so runs are deterministic.
#include <cstdint>
#include <map>
#include <vector>

#include "control/observation.h"
#include "core/math.h"
#include "core/rng.h"
#include "eval/faults.h"
#include "model/world.h"

namespace formsim::eval {

struct RadioStats {
  long sent = 0;       // broadcasts
  long delivered = 0;  // receptions
  long lost = 0;       // receptions dropped by loss
  long out_of_range = 0;
  long blocked = 0;  // receptions a radio fault (jamming, partition) prevented
};

class RadioChannel {
 public:
  RadioChannel(const model::RadioSpec& spec, std::uint64_t seed);

  // Queues a robot's outbox, sent at t_s from position p_W (an obstacle message only with the
  // world's obstacle_broadcast: without it the robot has no such channel).
  void send(int from_id, const Vec2& p_W, const control::Outbox& out, double t_s);

  struct Receiver {
    int id;
    Vec2 p_W;
  };
  // Delivers every queued message due by t_s to each receiver (never to its sender). `inboxes`
  // is keyed by receiver id; each inbox comes out sorted by sender id.
  void deliver(double t_s, const std::vector<Receiver>& receivers,
               std::map<int, control::Inbox>& inboxes);

  const RadioStats& stats() const { return stats_; }
  // The trial's faults (radio_jamming, radio_partition); must outlive the channel.
  void set_faults(const Faults* faults) { faults_ = faults; }

 private:
  enum class Kind { heartbeat, conductor, obstacle };
  struct Message {
    double sent_s;
    int from_id;
    Vec2 from_W;
    Kind kind;
    std::string formation;  // a conductor message's
    int turn_sign = 0;      // an obstacle message's
  };
  model::RadioSpec spec_;
  std::uint64_t seed_;
  std::vector<Message> queue_;  // in send order (runner sends robots in id order)
  std::map<int, RngStream> loss_rng_;
  RadioStats stats_;
  const Faults* faults_ = nullptr;
};

}  // namespace formsim::eval
