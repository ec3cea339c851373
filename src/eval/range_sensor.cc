#include "eval/range_sensor.h"

#include "eval/stage_clock.h"

namespace formsim::eval {

void RangeSensor::update(const SensorContext& c) {
  const auto t0 = StageClock::now();
  for (std::size_t i = 0; i < c.robots.size(); ++i)
    if (c.robots[i].alive) (c.physics.*scan_)(static_cast<int>(i), c.robots[i].*ranges_m_);
  c.record.summary.stage_times.physics_s += seconds_since(t0);
}

}  // namespace formsim::eval
