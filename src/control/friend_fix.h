#pragma once
// A follower's measurement of its friend from one camera frame and laser scan: the bearing from
// the marker's blob, the range from the laser, or from the marker's size in the image when the
// laser sees nothing there or only something that hides part of the friend.
#include <optional>

#include "control/observation.h"
#include "core/body_geometry.h"
#include "core/controller_def.h"
#include "core/math.h"

namespace formsim::control {

// A friend measurement from one frame: its B origin in the observer's B frame.
struct FriendFix {
  Vec2 p_B_m;
  bool from_laser;  // false: range from the marker's apparent width
  // The laser's range was that of something in front of a partly hidden friend. The friend is
  // then on the camera ray between near_p_B_m and p_B_m: beyond the occluder, no further than
  // the marker's width allows, within what its height in the image says.
  bool occluded = false;
  Vec2 near_p_B_m = Vec2::Zero();
};
// The largest blob of the friend's colour gives the bearing; the laser beams near it, fitted with
// the friend's chassis outline (with our heading), the range; without laser hits there, the
// marker's apparent width. nullopt: no blob of that colour, or no camera.
std::optional<FriendFix> locate_friend(const ControllerDef& def, const BodyGeometry& body,
                                       const Observation& obs, int friend_id);

}  // namespace formsim::control
