#include "eval/sonar_sensor.h"

#include <chrono>

namespace formsim::eval {

void SonarSensor::update(const SensorContext& c) {
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < c.robots.size(); ++i)
    if (c.robots[i].alive) c.physics.sonar_scan(static_cast<int>(i), c.robots[i].sonar_ranges_m);
  c.record.summary.stage_times.physics_s +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace formsim::eval
