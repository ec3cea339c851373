// A follower as a formsim controller plugin (formsim/plugin.h): it keeps its friend's marker
// centred at `camangle` degrees by turning, and holds `d` metres to the friend with the laser
// beam at the marker's bearing. Parameters (all optional):
//   friend         the robot to follow (default: own id - 1)
//   camangle       degrees, CCW, where the friend should be seen from the body (default 0)
//   d              metres between the two robots' body origins (default 0.7)
//   laser_offset_m what the laser range misses of d (default: from the observation's geometry,
//                  the laser's mount ahead of the body origin plus the friend's body behind its
//                  origin)
// No exception may leave these functions: every entry point catches and reports an error.
#include <formsim/plugin.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <new>
#include <string>

#define EXPORT extern "C" __attribute__((visibility("default")))

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Follower {
  int friend_id = 0;
  double camangle_rad = 0.0;
  double d_m = 0.7;
  double laser_offset_m = -1.0;  // < 0: from the robot's geometry
  // Controller state.
  double integral_m_s = 0.0;  // integral part of the speed (the friend's own speed, in the end)
  double last_t_s = -1.0;
  double last_seen_bearing_rad = 0.0;
  bool seen_once = false;
};

double clamp(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }

bool parse_number(const char* text, double& out) {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(out);
}

// Range to the friend along `bearing_rad` (body frame): the nearest of the beams around it.
double laser_range_at(const formsim_observation& o, double bearing_rad) {
  if (o.n_laser < 2 || o.laser_fov_rad <= 0) return -1.0;
  const double step = o.laser_fov_rad / (o.n_laser - 1);
  const double index = (bearing_rad + 0.5 * o.laser_fov_rad) / step;
  const int centre = static_cast<int>(std::lround(index));
  double best = -1.0;
  for (int i = centre - 2; i <= centre + 2; ++i) {
    if (i < 0 || i >= o.n_laser) continue;
    const double r = o.laser_ranges_m[i];
    if (r > 0 && r < o.laser_range_max_m && (best < 0 || r < best)) best = r;
  }
  return best;
}

}  // namespace

EXPORT uint32_t formsim_plugin_abi_version(void) { return FORMSIM_PLUGIN_ABI_VERSION; }

EXPORT void* formsim_controller_create(int32_t robot_id, const formsim_param* params,
                                       int32_t n_params, char* error, size_t error_size) {
  try {
    auto* f = new Follower;
    f->friend_id = robot_id - 1;
    for (int32_t i = 0; i < n_params; ++i) {
      const std::string key = params[i].key;
      double v = 0.0;
      if (!parse_number(params[i].value, v)) {
        std::snprintf(error, error_size, "parameter %s: '%s' is not a number", params[i].key,
                      params[i].value);
        delete f;
        return nullptr;
      }
      if (key == "friend") {
        f->friend_id = static_cast<int>(v);
      } else if (key == "camangle") {
        f->camangle_rad = v * kPi / 180.0;
      } else if (key == "d") {
        f->d_m = v;
      } else if (key == "laser_offset_m") {
        f->laser_offset_m = v;
      } else {
        std::snprintf(error, error_size,
                      "unknown parameter '%s' (expected friend, camangle, d, laser_offset_m)",
                      params[i].key);
        delete f;
        return nullptr;
      }
    }
    if (f->friend_id < 1) {
      std::snprintf(error, error_size, "robot %d has no friend: give the parameter friend",
                    static_cast<int>(robot_id));
      delete f;
      return nullptr;
    }
    return f;
  } catch (const std::exception& e) {
    std::snprintf(error, error_size, "%s", e.what());
    return nullptr;
  }
}

EXPORT int32_t formsim_controller_step(void* controller, const formsim_observation* obs,
                                       formsim_command* cmd, char* error, size_t error_size) {
  try {
    Follower& f = *static_cast<Follower*>(controller);
    const formsim_observation& o = *obs;
    const double dt = f.last_t_s < 0 ? 0.0 : o.t_s - f.last_t_s;
    f.last_t_s = o.t_s;

    cmd->watch_ids[0] = f.friend_id;
    cmd->n_watch_ids = 1;
    cmd->send_heartbeat = 1;
    cmd->friend_id = f.friend_id;
    cmd->camangle_rad = f.camangle_rad;

    const formsim_blob* marker = nullptr;
    for (int32_t i = 0; i < o.n_blobs; ++i)
      if (o.blobs[i].color_id == f.friend_id) marker = &o.blobs[i];

    if (!marker || o.fx_px <= 0) {
      // Lost: look where the friend should be and turn towards where it was last seen.
      cmd->pan_target_rad = f.camangle_rad;
      const double side = f.seen_once && f.last_seen_bearing_rad < f.camangle_rad ? -1.0 : 1.0;
      cmd->rspeed_rad_s = 0.6 * side;
      cmd->tspeed_m_s = 0.0;
      f.integral_m_s *= 0.98;  // forget the friend's speed slowly
      return 0;
    }

    // The marker's bearing from the body: the pan encoder plus its angle in the picture.
    const double bearing_rad = o.pan_rad + std::atan((o.cx_px - marker->cx_px) / o.fx_px);
    f.last_seen_bearing_rad = bearing_rad;
    f.seen_once = true;

    // Centre it at camangle by turning; the camera follows the marker meanwhile, so that it
    // stays in view while the body comes round.
    const double bearing_error_rad = std::remainder(bearing_rad - f.camangle_rad, 2 * kPi);
    cmd->rspeed_rad_s = clamp(2.0 * bearing_error_rad, -1.2, 1.2);
    cmd->pan_target_rad = clamp(bearing_rad, -1.5, 1.5);

    // Hold d with the laser beam at the marker's bearing (PI: the integral learns the friend's
    // speed, which a proportional term alone would trail behind).
    const double range_m = laser_range_at(o, bearing_rad);
    if (range_m < 0) {
      cmd->tspeed_m_s = clamp(f.integral_m_s, 0.0, 0.6);
      return 0;
    }
    const double offset_m =
        f.laser_offset_m >= 0.0
            ? f.laser_offset_m
            : obs->laser_mount_x_m + obs->chassis_half_length_m - obs->chassis_center_x_m;
    const double distance_error_m = range_m + offset_m - f.d_m;
    // Drive only when roughly facing the friend; turn on the spot otherwise.
    const double facing = std::cos(clamp(bearing_rad, -kPi / 2, kPi / 2));
    f.integral_m_s = clamp(f.integral_m_s + 0.5 * distance_error_m * dt, -0.2, 0.6);
    cmd->tspeed_m_s = clamp((1.5 * distance_error_m + f.integral_m_s) * facing, -0.3, 0.6);
    return 0;
  } catch (const std::exception& e) {
    std::snprintf(error, error_size, "%s", e.what());
    return 1;
  }
}

EXPORT void formsim_controller_destroy(void* controller) {
  delete static_cast<Follower*>(controller);
}
