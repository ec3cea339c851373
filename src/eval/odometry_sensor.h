#pragma once
// Dead reckoning as a Pioneer with the gyro kit does it: distance from the wheel encoders
// (midpoint integration; slip shows up as odometry error), heading change from the gyro, so that
// a bump that slides the wheels sideways does not corrupt the heading. The gyro is ideal for now
// (the chassis' true yaw change). Updates RobotRuntime::odometry at odometry.rate_hz (10 Hz, like
// the P2OS pose report that comes with every control cycle, by default).
#include <vector>

#include "eval/sensor.h"
#include "model/world.h"

namespace formsim::eval {

class OdometrySensor final : public Sensor {
 public:
  OdometrySensor(const model::World& world, double rate_hz, double step_hz);
  void add_robot(const sim::PhysicsWorld& physics, int index) override;

 private:
  void update(const SensorContext& c) override;
  double wheel_radius_m_;
  struct Last {
    sim::WheelOdometry wheels;
    double gyro_yaw_rad = 0.0;
  };
  std::vector<Last> last_;  // per robot index, at its previous update
};

}  // namespace formsim::eval
