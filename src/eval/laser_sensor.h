#pragma once
// The laser scanner, on its own schedule: every live robot's RobotRuntime::laser_ranges_m is
// replaced by a fresh scan (sim::PhysicsWorld::laser_scan) when due and holds it in between.
#include "eval/sensor.h"

namespace formsim::eval {

class LaserSensor final : public Sensor {
 public:
  using Sensor::Sensor;
  void add_robot(const sim::PhysicsWorld&, int) override {}

 private:
  void update(const SensorContext& c) override;
};

}  // namespace formsim::eval
