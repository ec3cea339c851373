#pragma once
// Radio: broadcast heartbeats (id), conductor messages (formation) and, opt-in, obstacle messages.
// Plain data: model::World holds it as the world's `radio` section; the radio channel and the
// controllers read it.
namespace formsim {

struct RadioParams {
  double heartbeat_hz = 5.0;
  double conductor_msg_hz = 2.0;  // the conductor repeats the current formation this often
  double loss = 0.0;              // drop probability per message and receiver
  double latency_s = 0.0;         // delivery delay (rounded up to control ticks)
  double range_m = 0.0;           // 0: unlimited
  double timeout_s = 1.0;         // a robot unheard for this long is dead
  // Robots whose look-ahead meets an obstacle in their path say so (formsim::ObstacleMessage),
  // and followers use what their friend says (controller.friend_obstacle_*). Off: the paper's
  // protocol, as its experiments ran it.
  bool obstacle_broadcast = false;
};

}  // namespace formsim
