#include "eval/range_sensor.h"

#include <algorithm>

#include "eval/stage_clock.h"

namespace formsim::eval {

void RangeSensor::update(const SensorContext& c) {
  const auto t0 = StageClock::now();
  for (std::size_t i = 0; i < c.robots.size(); ++i) {
    RobotRuntime& r = c.robots[i];
    if (!r.alive) continue;
    std::vector<double>& ranges = r.*ranges_m_;
    (c.physics.*scan_)(static_cast<int>(i), ranges);
    if (faults_ && faults_->affects(fault_kind_, r.id))
      std::fill(ranges.begin(), ranges.end(), max_range_m_);
  }
  c.record.summary.stage_times.physics_s += seconds_since(t0);
}

}  // namespace formsim::eval
