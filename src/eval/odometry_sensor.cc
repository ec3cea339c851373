#include "eval/odometry_sensor.h"

#include <cmath>

#include "eval/stage_clock.h"

namespace formsim::eval {
namespace {

void integrate_odometry(Pose2& odom, const sim::WheelOdometry& prev, const sim::WheelOdometry& now,
                        double gyro_dyaw_rad, double wheel_radius_m) {
  const double dl = (now.left_angle_rad - prev.left_angle_rad) * wheel_radius_m;
  const double dr = (now.right_angle_rad - prev.right_angle_rad) * wheel_radius_m;
  const double ds = 0.5 * (dl + dr);
  const double mid = odom.yaw_rad + 0.5 * gyro_dyaw_rad;
  odom.x_m += ds * std::cos(mid);
  odom.y_m += ds * std::sin(mid);
  odom.yaw_rad = wrap_angle_rad(odom.yaw_rad + gyro_dyaw_rad);
}

}  // namespace

OdometrySensor::OdometrySensor(const model::World& world, double rate_hz, double step_hz)
    : Sensor(rate_hz, step_hz), wheel_radius_m_(world.robot.wheel_radius_m) {}

void OdometrySensor::add_robot(const sim::PhysicsWorld& physics, int index) {
  last_.resize(static_cast<std::size_t>(index) + 1);
  last_[static_cast<std::size_t>(index)] = {physics.wheel_odometry(index),
                                            physics.robot_pose_W(index).yaw_rad};
}

void OdometrySensor::update(const SensorContext& c) {
  const auto t0 = StageClock::now();
  for (std::size_t i = 0; i < c.robots.size(); ++i) {
    if (!c.robots[i].alive) continue;
    const int k = static_cast<int>(i);
    const auto wheels = c.physics.wheel_odometry(k);
    const double yaw = c.physics.robot_pose_W(k).yaw_rad;
    integrate_odometry(c.robots[i].odometry, last_[i].wheels, wheels,
                       wrap_angle_rad(yaw - last_[i].gyro_yaw_rad), wheel_radius_m_);
    last_[i] = {wheels, yaw};
  }
  c.record.summary.stage_times.physics_s += seconds_since(t0);
}

}  // namespace formsim::eval
