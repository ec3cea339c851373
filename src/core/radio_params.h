#pragma once
// Radio: broadcast heartbeats (id) and conductor messages (formation), per robot. Plain data:
// model::World holds it as the world's `radio` section; the radio channel and the controllers
// read it.
namespace formsim {

struct RadioParams {
  double heartbeat_hz = 5.0;
  double conductor_msg_hz = 2.0;  // the conductor repeats the current formation this often
  double loss = 0.0;              // drop probability per message and receiver
  double latency_s = 0.0;         // delivery delay (rounded up to control ticks)
  double range_m = 0.0;           // 0: unlimited
  double timeout_s = 1.0;         // a robot unheard for this long is dead
};

}  // namespace formsim
