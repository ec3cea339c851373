#pragma once
// A ray-cast range sensor on its own schedule: the SICK laser (laser.rate_hz) and the sonar ring
// (the controller's rate: the Pioneer reports its sonars with every cycle). When due, every live
// robot's ranges (a RobotRuntime member) are replaced by a fresh scan from the physics world, and
// held in between.
#include <vector>

#include "eval/faults.h"
#include "eval/sensor.h"

namespace formsim::eval {

class RangeSensor final : public Sensor {
 public:
  using Scan = void (sim::PhysicsWorld::*)(int robot, std::vector<double>& ranges_m) const;

  // e.g. RangeSensor(rate, step_hz, &sim::PhysicsWorld::laser_scan, &RobotRuntime::laser_ranges_m)
  RangeSensor(double rate_hz, double step_hz, Scan scan,
              std::vector<double> RobotRuntime::*ranges_m)
      : Sensor(rate_hz, step_hz), scan_(scan), ranges_m_(ranges_m) {}
  void add_robot(const sim::PhysicsWorld&, int) override {}
  // While a fault of `kind` holds a robot, its every range reads max_range_m (no returns).
  // `faults` must outlive the sensor.
  void set_faults(const Faults* faults, model::FaultKind kind, double max_range_m) {
    faults_ = faults;
    fault_kind_ = kind;
    max_range_m_ = max_range_m;
  }

 private:
  void update(const SensorContext& c) override;
  Scan scan_;
  std::vector<double> RobotRuntime::*ranges_m_;
  const Faults* faults_ = nullptr;
  model::FaultKind fault_kind_ = model::FaultKind::laser_failure;
  double max_range_m_ = 0.0;
};

}  // namespace formsim::eval
