#pragma once
// The first follower controller (walking skeleton): the conductor drives straight; a follower
// finds its friend's marker, estimates the friend's position from the blob bearing and the laser,
// and steers to the spot where the friend is seen at camangle and the desired distance.
// Observation in, Command out; all state lives in ControllerState, owned by the runner.
// The paper's full behaviour set (listeners, look-ahead, radio) replaces this in its own issue.
#include <optional>

#include "control/body_geometry.h"
#include "control/formation.h"
#include "control/observation.h"
#include "core/math.h"

namespace formsim::control {

struct ControllerParams {
  double dt_s = 0.1;  // control period
  double d_desired_m = 0.7;
  double conductor_speed_m_s = 0.3;
  double speed_max_m_s = 0.6;
  double reverse_speed_max_m_s = 0.3;
  double rspeed_max_rad_s = 1.5;
  double k_bearing = 1.5;   // rad/s of rspeed per rad of heading error toward the spot
  double k_distance = 1.0;  // 1/s: m/s of correction per m of position error
  double pan_max_rad = deg_to_rad(100.0);
  double search_pan_speed_rad_s = deg_to_rad(60.0);
  double lost_timeout_s = 1.5;     // keep predicting a friend not seen for this long
  double velocity_filter_s = 0.8;  // time constant of the friend velocity estimate
  double min_clearance_m = 0.12;   // last resort: no forward drive with anything this close ahead
  BodyGeometry body;
};

// A friend estimate in the odometry frame.
struct FriendTrack {
  bool valid = false;
  Vec2 p_odom_m = Vec2::Zero();    // friend's B origin
  Vec2 v_odom_m_s = Vec2::Zero();  // its velocity (low-pass filtered)
  double last_seen_s = -1e9;
  double last_update_s = -1e9;
  bool has_velocity = false;
};

struct ControllerState {
  ChainSlot slot;
  FriendTrack track;
  double search_pan_target_rad = 0.0;
  int search_sweeps = 0;
  // Diagnostics for logs and tests.
  bool friend_seen = false;
  double friend_range_m = 0.0;      // last measured distance to the friend (B origins)
  double friend_bearing_rad = 0.0;  // last measured bearing of the friend from B
};

// One control tick.
Command control_step(const ControllerParams& params, ControllerState& state,
                     const Observation& obs);

// A friend measurement from one frame: its B origin in the observer's B frame.
struct FriendFix {
  Vec2 p_B_m;
  bool from_laser;  // false: range from the marker's apparent width
};
std::optional<FriendFix> locate_friend(const ControllerParams& params, const Observation& obs,
                                       int friend_id);

}  // namespace formsim::control
