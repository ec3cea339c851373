#pragma once
// The world's scripted events (formation switches, speed changes, removals, late-comers): when
// they are due and whom a removal takes. Applying them is the trial's: they touch the physics,
// the robots and the scoring.
#include <cstdint>
#include <optional>
#include <vector>

#include "core/pose2.h"
#include "formation/chain.h"
#include "model/world.h"

namespace formsim::eval {

class EventSchedule {
 public:
  explicit EventSchedule(const std::vector<model::WorldEvent>& events);
  // The indices of the events due now (by time or the conductor's travel) that have not fired
  // yet, in world order; each is returned once.
  std::vector<int> take_due(double t_s, double conductor_travel_m);

 private:
  const std::vector<model::WorldEvent>& events_;
  std::vector<bool> fired_;
};

// The ids a removal takes, every target resolved against the chain and the live ids (sorted) as
// they are now: an id, the conductor, or k robots from the chain's ends, alternating, lowest id
// first.
std::vector<int> removal_victims(const std::vector<model::RemoveTarget>& targets,
                                 const std::vector<formation::ChainSlot>& chain,
                                 const std::vector<int>& live_ids);

// A robot's start pose: pose_W with, when a half range is given, a random heading offset drawn
// from the robot's own seeded stream.
Pose2 start_pose(std::uint64_t seed, int id, const Pose2& pose_W,
                 const std::optional<double>& yaw_random_half_range_rad);

}  // namespace formsim::eval
