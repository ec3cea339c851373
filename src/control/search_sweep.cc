#include "control/search_sweep.h"

#include <cmath>

namespace formsim::control {

double sweep_pan(const ControllerParams& p, ControllerState& s, const Observation& obs,
                 double camangle_rad, bool turning) {
  if (std::abs(s.search_pan_target_rad) < 1e-9)
    s.search_pan_target_rad = camangle_rad >= 0 ? p.ptz.pan_max_rad : -p.ptz.pan_max_rad;
  if (std::abs(obs.pan_rad - s.search_pan_target_rad) < p.def.search_pan_reached_rad) {
    // A friend expected where the camera at the pan limit looks (a line's +-90 deg) and not
    // found by the first sweep, which ended there, is most likely just past that limit: the
    // robot's heading is off toward the other side. So the turn goes toward the camangle's side
    // at once, the camera held at the limit, rather than sweeping back over the side where the
    // friend is not expected and turning the long way round. A friend expected nearer ahead
    // (a circle forming from a line) may as well be on the other side: the sweep goes back.
    const double half_view_rad = std::atan2(obs.camera.cx_px, obs.camera.fx_px);
    if (turning && s.search_sweeps == 0 &&
        std::abs(camangle_rad) >= p.ptz.pan_max_rad - half_view_rad) {
      s.search_sweeps = 1;
      s.search_turn_sign = s.search_pan_target_rad >= 0 ? 1.0 : -1.0;
      s.search_hold_yaw_rad = obs.odometry.yaw_rad;  // held from the turn's start
      return s.search_pan_target_rad;
    }
    if (turning && s.search_sweeps >= 1 &&
        (s.search_pan_target_rad >= 0 ? 1.0 : -1.0) == s.search_turn_sign) {
      const double yaw = obs.odometry.yaw_rad;
      if (s.search_hold_yaw_rad)
        s.search_hold_turned_rad += std::abs(wrap_angle_rad(yaw - *s.search_hold_yaw_rad));
      s.search_hold_yaw_rad = yaw;
      const double blind_rad = 2.0 * (kPi - p.ptz.pan_max_rad - half_view_rad);
      if (s.search_hold_turned_rad < blind_rad) return s.search_pan_target_rad;
    }
    s.search_pan_target_rad = -s.search_pan_target_rad;
    // The turn keeps the direction the camera sweeps at the end of the first sweep (so it does
    // not rock back and forth with every sweep).
    if (++s.search_sweeps == 1) s.search_turn_sign = s.search_pan_target_rad >= 0 ? 1.0 : -1.0;
  }
  return s.search_pan_target_rad;
}

}  // namespace formsim::control
