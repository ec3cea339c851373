#include "eval/trial_events.h"

#include "core/rng.h"

namespace formsim::eval {

EventSchedule::EventSchedule(const std::vector<model::WorldEvent>& events)
    : events_(events), fired_(events.size(), false) {}

std::vector<int> EventSchedule::take_due(double t_s, double conductor_travel_m) {
  std::vector<int> due;
  for (std::size_t i = 0; i < events_.size(); ++i) {
    if (fired_[i]) continue;
    const auto& e = events_[i];
    if ((e.at_time_s && t_s >= *e.at_time_s - 1e-9) ||
        (e.at_conductor_travel_m && conductor_travel_m >= *e.at_conductor_travel_m)) {
      fired_[i] = true;
      due.push_back(static_cast<int>(i));
    }
  }
  return due;
}

std::vector<int> removal_victims(const std::vector<model::RemoveTarget>& targets,
                                 const std::vector<formation::ChainSlot>& chain,
                                 const std::vector<int>& live_ids) {
  std::vector<int> victims;
  for (const auto& target : targets) {
    switch (target.kind) {
      case model::RemoveTarget::Kind::id:
        victims.push_back(target.value);
        break;
      case model::RemoveTarget::Kind::conductor:
        for (const auto& s : chain)
          if (s.conductor) victims.push_back(s.id);
        break;
      case model::RemoveTarget::Kind::peripheral: {
        std::size_t lo = 0, hi = live_ids.size();
        for (int k = 0; k < target.value && lo < hi; ++k)
          victims.push_back(k % 2 == 0 ? live_ids[lo++] : live_ids[--hi]);
        break;
      }
    }
  }
  return victims;
}

Pose2 start_pose(std::uint64_t seed, int id, const Pose2& pose_W,
                 const std::optional<double>& yaw_random_half_range_rad) {
  Pose2 pose = pose_W;
  if (yaw_random_half_range_rad) {
    RngStream rng = RngStream::for_purpose(seed, 0, id, "start_heading");
    pose.yaw_rad = wrap_angle_rad(
        pose.yaw_rad + rng.uniform(-*yaw_random_half_range_rad, *yaw_random_half_range_rad));
  }
  return pose;
}

}  // namespace formsim::eval
