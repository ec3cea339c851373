#include "eval/control_robots.h"

#include <cmath>
#include <map>
#include <string>

#include "core/diagnostics.h"

namespace formsim::eval {

formsim::RobotGeometry robot_geometry(const BodyGeometry& body) {
  formsim::RobotGeometry geometry;
  geometry.camera_mount_x_m = body.camera_mount_B_m.x();
  geometry.camera_mount_y_m = body.camera_mount_B_m.y();
  geometry.laser_mount_x_m = body.laser_mount_B_m.x();
  geometry.laser_mount_y_m = body.laser_mount_B_m.y();
  geometry.marker_x_m = body.marker_B_m.x();
  geometry.marker_y_m = body.marker_B_m.y();
  geometry.marker_radius_m = body.marker_radius_m;
  geometry.chassis_center_x_m = body.chassis_center_B_m.x();
  geometry.chassis_center_y_m = body.chassis_center_B_m.y();
  geometry.chassis_half_length_m = body.chassis_half_size_m.x();
  geometry.chassis_half_width_m = body.chassis_half_size_m.y();
  geometry.sonar_yaw_rad = body.sonar_yaw_rad;
  return geometry;
}

void observe_robots(const model::World& world, const Intrinsics& k,
                    const formsim::RobotGeometry& geometry, const control::OperatorOrders& orders,
                    const sim::PhysicsWorld& physics, RadioChannel& radio,
                    const std::vector<RobotRuntime>& robots,
                    std::vector<control::Observation>& out) {
  const double t = physics.time_s();
  std::vector<RadioChannel::Receiver> receivers;
  for (std::size_t i = 0; i < robots.size(); ++i)
    if (robots[i].alive)
      receivers.push_back({robots[i].id, physics.robot_pose_W(static_cast<int>(i)).position()});
  std::map<int, control::Inbox> inboxes;
  radio.deliver(t, receivers, inboxes);

  out.resize(robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const RobotRuntime& r = robots[i];
    if (!r.alive) continue;
    const int idx = static_cast<int>(i);
    control::Observation& obs = out[i];
    obs.t_s = t;
    obs.robot_id = r.id;
    obs.camera_fresh = r.camera_fresh;
    obs.blobs = r.blobs;
    obs.camera = {k.fx_px, k.cx_px, world.camera.width_px,
                  k.fy_px, k.cy_px, world.camera.height_px};
    if (r.camera_frame) {
      obs.image = view_of(*r.camera_frame);
      obs.image.owner = r.camera_frame;
    } else {
      obs.image = {};
    }
    obs.image_t_s = r.camera_frame_t_s;
    obs.pan_rad = physics.pan_encoder_rad(idx);  // the controller reads the encoder
    obs.laser_ranges_m = r.laser_ranges_m;
    obs.laser_fov_rad = world.laser.fov_rad;
    obs.laser_range_max_m = world.laser.range_m;
    obs.sonar_ranges_m = r.sonar_ranges_m;
    obs.odometry = r.odometry;
    obs.inbox = std::move(inboxes[r.id]);
    obs.orders = orders;
    obs.geometry = geometry;
  }
}

void command_robots(const std::vector<control::Observation>& observations,
                    const std::vector<std::optional<control::Command>>& external,
                    sim::PhysicsWorld& physics, RadioChannel& radio,
                    std::vector<RobotRuntime>& robots) {
  const double t = physics.time_s();
  for (std::size_t i = 0; i < robots.size(); ++i) {
    RobotRuntime& r = robots[i];
    if (!r.alive) continue;
    const int idx = static_cast<int>(i);
    if (i < external.size() && external[i]) {
      r.command = *external[i];
      r.telemetry = {};
    } else {
      formsim::Telemetry telemetry;
      try {
        r.command = r.controller->step(observations[i], telemetry);
      } catch (const std::exception& e) {
        throw Error("the controller of robot " + std::to_string(r.id) + " failed: " + e.what());
      }
      r.telemetry = std::move(telemetry);
    }
    const control::Command& c = r.command;
    if (!std::isfinite(c.tspeed_m_s) || !std::isfinite(c.rspeed_rad_s) ||
        !std::isfinite(c.pan_target_rad) || (c.pan_rate_rad_s && !std::isfinite(*c.pan_rate_rad_s)))
      throw Error("the controller of robot " + std::to_string(r.id) +
                  " commanded a speed or pan angle that is not a finite number");
    if (r.telemetry.watch_ids.empty()) r.telemetry.watch_ids = r.command.watch_ids;
    r.camera_fresh = false;  // used: fresh again only with the camera's next delivered frame
    physics.set_drive(idx, r.command.tspeed_m_s, r.command.rspeed_rad_s);
    if (r.command.pan_rate_rad_s)
      physics.set_pan_command(idx, {PtzMode::velocity, *r.command.pan_rate_rad_s});
    else
      physics.set_pan_target(idx, r.command.pan_target_rad);
    radio.send(r.id, physics.robot_pose_W(idx).position(), r.command.outbox, t);
  }
}

}  // namespace formsim::eval
