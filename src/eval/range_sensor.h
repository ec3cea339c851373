#pragma once
// A ray-cast range sensor on its own schedule: the SICK laser (laser.rate_hz) and the sonar ring
// (the controller's rate: the Pioneer reports its sonars with every cycle). When due, every live
// robot's ranges (a RobotRuntime member) are replaced by a fresh scan from the physics world, and
// held in between.
#include <vector>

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

 private:
  void update(const SensorContext& c) override;
  Scan scan_;
  std::vector<double> RobotRuntime::*ranges_m_;
};

}  // namespace formsim::eval
