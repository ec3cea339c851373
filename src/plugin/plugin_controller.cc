#include "plugin/plugin_controller.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "formsim/error.h"
#include "plugin/active_call.h"
#include "plugin/c_params.h"

namespace formsim::plugin {
namespace {

// A count outside the array is clamped rather than failed: the ids inside are still valid.
std::vector<int> watch_ids_of(const formsim_command& c) {
  const std::int32_t n = std::clamp<std::int32_t>(c.n_watch_ids, 0, FORMSIM_MAX_WATCH_IDS);
  return {c.watch_ids, c.watch_ids + n};
}

Telemetry telemetry_of(const formsim_command& c) {
  Telemetry t;
  t.conductor = c.conductor != 0;
  t.friend_id = c.friend_id;
  t.camangle_rad = c.camangle_rad;
  t.watch_ids = watch_ids_of(c);
  return t;
}

}  // namespace

PluginController::PluginController(std::shared_ptr<const PluginLibrary> library, int robot_id,
                                   const PluginParams& params, std::string label)
    : instance_(library, "controller", library->controller().create, library->controller().destroy,
                robot_id, params, std::move(label)) {}

Command PluginController::step(const Observation& obs, Telemetry& telemetry) {
  formsim_observation o{};
  o.t_s = obs.t_s;
  o.robot_id = obs.robot_id;
  o.camera_fresh = obs.camera_fresh ? 1 : 0;

  blobs_.clear();
  for (const Blob& b : obs.blobs)
    blobs_.push_back(
        {b.color_id, b.cx_px, b.cy_px, b.area_px, b.left_px, b.top_px, b.right_px, b.bottom_px});
  o.blobs = blobs_.data();
  o.n_blobs = static_cast<std::int32_t>(blobs_.size());

  o.fx_px = obs.camera.fx_px;
  o.fy_px = obs.camera.fy_px;
  o.cx_px = obs.camera.cx_px;
  o.cy_px = obs.camera.cy_px;
  o.camera_width_px = obs.camera.width_px;
  o.camera_height_px = obs.camera.height_px;
  if (!obs.image.empty())
    o.image = {obs.image.rgba, obs.image.width_px, obs.image.height_px, obs.image.stride_bytes};
  o.image_t_s = obs.image_t_s;
  o.pan_rad = obs.pan_rad;

  // The range arrays are handed over as they are: doubles in both.
  o.laser_ranges_m = obs.laser_ranges_m.data();
  o.n_laser = static_cast<std::int32_t>(obs.laser_ranges_m.size());
  o.laser_fov_rad = obs.laser_fov_rad;
  o.laser_range_max_m = obs.laser_range_max_m;
  o.sonar_ranges_m = obs.sonar_ranges_m.data();
  o.n_sonar = static_cast<std::int32_t>(obs.sonar_ranges_m.size());
  o.odometry_x_m = obs.odometry.x_m;
  o.odometry_y_m = obs.odometry.y_m;
  o.odometry_yaw_rad = obs.odometry.yaw_rad;

  heartbeat_ids_.clear();
  for (const Heartbeat& h : obs.inbox.heartbeats) heartbeat_ids_.push_back(h.from_id);
  o.heartbeat_ids = heartbeat_ids_.data();
  o.n_heartbeats = static_cast<std::int32_t>(heartbeat_ids_.size());
  conductor_ids_.clear();
  conductor_formations_.clear();
  for (const ConductorMessage& m : obs.inbox.conductor) {
    conductor_ids_.push_back(m.from_id);
    conductor_formations_.push_back(m.formation.c_str());
  }
  o.conductor_ids = conductor_ids_.data();
  o.conductor_formations = conductor_formations_.data();
  o.n_conductor = static_cast<std::int32_t>(conductor_ids_.size());

  o.order_switch_to = obs.orders.switch_to ? obs.orders.switch_to->c_str() : nullptr;
  o.has_order_speed = obs.orders.conductor_speed_m_s ? 1 : 0;
  o.order_speed_m_s = obs.orders.conductor_speed_m_s.value_or(0.0);
  const RobotGeometry& g = obs.geometry;
  o.camera_mount_x_m = g.camera_mount_x_m;
  o.camera_mount_y_m = g.camera_mount_y_m;
  o.laser_mount_x_m = g.laser_mount_x_m;
  o.laser_mount_y_m = g.laser_mount_y_m;
  o.marker_x_m = g.marker_x_m;
  o.marker_y_m = g.marker_y_m;
  o.marker_radius_m = g.marker_radius_m;
  o.chassis_center_x_m = g.chassis_center_x_m;
  o.chassis_center_y_m = g.chassis_center_y_m;
  o.chassis_half_length_m = g.chassis_half_length_m;
  o.chassis_half_width_m = g.chassis_half_width_m;
  o.sonar_yaw_rad =
      g.sonar_yaw_rad.size() == obs.sonar_ranges_m.size() ? g.sonar_yaw_rad.data() : nullptr;

  formsim_command c{};
  c.friend_id = -1;
  std::int32_t rc = 0;
  {
    const ActiveCall call(instance_.label().c_str());
    rc = instance_.library().controller().step(instance_.get(), &o, &c, instance_.error_buffer(),
                                               PluginInstance::kErrorSize);
  }
  if (rc != 0)
    instance_.fail_with_message("formsim_controller_step returned " + std::to_string(rc));

  if (!std::isfinite(c.tspeed_m_s) || !std::isfinite(c.rspeed_rad_s) ||
      !std::isfinite(c.pan_target_rad) || (c.pan_velocity_mode && !std::isfinite(c.pan_rate_rad_s)))
    instance_.fail("formsim_controller_step wrote a speed or pan angle that is not finite");
  if (!std::memchr(c.conductor_formation, '\0', sizeof c.conductor_formation))
    instance_.fail(
        "formsim_controller_step wrote a conductor_formation without its terminating NUL (at "
        "most " +
        std::to_string(FORMSIM_MAX_FORMATION_NAME - 1) + " characters)");

  Command cmd;
  cmd.watch_ids = watch_ids_of(c);
  cmd.tspeed_m_s = c.tspeed_m_s;
  cmd.rspeed_rad_s = c.rspeed_rad_s;
  cmd.pan_target_rad = c.pan_target_rad;
  if (c.pan_velocity_mode) cmd.pan_rate_rad_s = c.pan_rate_rad_s;
  cmd.outbox.heartbeat = c.send_heartbeat != 0;
  if (c.send_conductor)
    cmd.outbox.conductor = ConductorMessage{instance_.robot_id(), c.conductor_formation};

  telemetry = telemetry_of(c);
  return cmd;
}

Telemetry PluginController::initial_telemetry() const {
  const auto initial = instance_.library().controller().initial_telemetry;
  if (!initial) return {};
  formsim_command c{};
  c.friend_id = -1;
  {
    const ActiveCall call(instance_.label().c_str());
    initial(instance_.get(), &c);
  }
  return telemetry_of(c);
}

}  // namespace formsim::plugin
