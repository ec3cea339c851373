#pragma once
// The sonar ring, on its own schedule (the controller's rate: the Pioneer reports its sonars
// with every cycle): every live robot's RobotRuntime::sonar_ranges_m is replaced by a fresh scan
// (sim::PhysicsWorld::sonar_scan) when due and holds it in between.
#include "eval/sensor.h"

namespace formsim::eval {

class SonarSensor final : public Sensor {
 public:
  using Sensor::Sensor;
  void add_robot(const sim::PhysicsWorld&, int) override {}

 private:
  void update(const SensorContext& c) override;
};

}  // namespace formsim::eval
