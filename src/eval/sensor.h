#pragma once
// A robot sensor of the trial loop, updated on its own schedule on the physics clock: its k-th
// update is due at the first physics step at or after k / rate_hz. Counting whole steps (rather
// than adding periods) keeps a sensor at the controller's rate exactly on the control ticks, and
// any rate free of drift. The loop offers every physics step to each sensor in a fixed order.
#include <cmath>
#include <cstdint>
#include <vector>

#include "eval/robot_runtime.h"
#include "io/trial_record.h"
#include "sim/physics_world.h"

namespace formsim::eval {

class SensorSchedule {
 public:
  // rate_hz and step_hz positive (the world loader checks them).
  SensorSchedule(double rate_hz, double step_hz)
      : rate_hz_(rate_hz), steps_per_update_(step_hz / rate_hz) {}

  double rate_hz() const { return rate_hz_; }
  double period_s() const { return 1.0 / rate_hz_; }
  // Updates so far: the sensor's own tick index (it keys the sensor's random streams).
  std::int64_t updates() const { return updates_; }
  // Whether an update is due at physics step `step` (the number of steps taken before it).
  bool due(std::int64_t step) const { return step >= step_of(updates_); }
  // The update due at `step` ran. At most one runs per step: updates whose time has also come
  // (a rate above the physics rate, which the loader refuses) are skipped.
  void advance(std::int64_t step) {
    ++updates_;
    while (step_of(updates_) <= step) ++updates_;
  }

 private:
  std::int64_t step_of(std::int64_t k) const {
    // The tolerance absorbs rounding in k * steps_per_update for rates that divide the step rate.
    return static_cast<std::int64_t>(std::ceil(static_cast<double>(k) * steps_per_update_ - 1e-6));
  }
  double rate_hz_;
  double steps_per_update_;
  std::int64_t updates_ = 0;
};

// What a sensor update reads and writes.
struct SensorContext {
  std::int64_t step = 0;  // physics steps taken so far
  sim::PhysicsWorld& physics;
  std::vector<RobotRuntime>& robots;  // index = physics robot index
  io::TrialRecord& record;            // perception rows, dropped frames, stage times
};

class Sensor {
 public:
  Sensor(double rate_hz, double step_hz) : schedule_(rate_hz, step_hz) {}
  virtual ~Sensor() = default;
  Sensor(const Sensor&) = delete;
  Sensor& operator=(const Sensor&) = delete;

  // Robot `index` joined the physics world (at start or by an event).
  virtual void add_robot(const sim::PhysicsWorld& physics, int index) = 0;
  // Runs the update if one is due at c.step; true when it ran.
  bool update_if_due(const SensorContext& c) {
    if (!schedule_.due(c.step)) return false;
    update(c);
    schedule_.advance(c.step);
    return true;
  }
  const SensorSchedule& schedule() const { return schedule_; }

 protected:
  virtual void update(const SensorContext& c) = 0;

 private:
  SensorSchedule schedule_;
};

}  // namespace formsim::eval
