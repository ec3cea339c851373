#pragma once
// The world's scheduled faults while they last (model::FaultSpec, started by events): which
// robots' camera, laser, pan unit, motors and radio misbehave now. The sensors, the radio and the
// trial's actuators ask this; the controllers never see it, only its effects.
#include <optional>
#include <vector>

#include "model/world.h"

namespace formsim::eval {

struct ActiveFault {
  int event_index = -1;  // the event that started it
  model::FaultSpec spec;
  std::optional<double> end_s;  // absent: for good
};

class Faults {
 public:
  void start(int event_index, const model::FaultSpec& spec, double t_s);
  // The faults whose time is up at t_s, removed, in the order they started.
  std::vector<ActiveFault> take_ended(double t_s);

  // Whether a fault of this kind holds robot `id` now (motor_failure: of either wheel).
  bool affects(model::FaultKind kind, int id) const;
  bool motor_failed(int id, model::Wheel wheel) const;
  // Whether a message from `from_id` cannot reach `to_id` now: the receiver is jammed, or a
  // partition puts the two in different groups (robots no group names form one more group).
  bool radio_blocked(int from_id, int to_id) const;
  bool empty() const { return active_.empty(); }

 private:
  std::vector<ActiveFault> active_;  // in start order
};

}  // namespace formsim::eval
