#include "eval/control_robots.h"

#include <map>

namespace formsim::eval {

void control_robots(const model::World& world, const control::ControllerParams& params,
                    const Intrinsics& intrinsics, const control::OperatorOrders& orders,
                    sim::PhysicsWorld& physics, RadioChannel& radio,
                    std::vector<RobotRuntime>& robots) {
  const double t = physics.time_s();
  std::vector<RadioChannel::Receiver> receivers;
  for (std::size_t i = 0; i < robots.size(); ++i)
    if (robots[i].alive)
      receivers.push_back({robots[i].id, physics.robot_pose_W(static_cast<int>(i)).position()});
  std::map<int, control::Inbox> inboxes;
  radio.deliver(t, receivers, inboxes);

  const Intrinsics& k = intrinsics;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    RobotRuntime& r = robots[i];
    if (!r.alive) continue;
    const int idx = static_cast<int>(i);
    control::Observation obs;
    obs.t_s = t;
    obs.camera_fresh = r.camera_fresh;
    obs.blobs = r.blobs;
    obs.camera = {k.fx_px, k.cx_px, world.camera.width_px};
    obs.pan_rad = physics.pan_encoder_rad(idx);  // the controller reads the encoder
    obs.laser_ranges_m = r.laser_ranges_m;
    obs.laser_fov_rad = world.laser.fov_rad;
    obs.laser_range_max_m = world.laser.range_m;
    obs.sonar_ranges_m = r.sonar_ranges_m;
    obs.odometry = r.odometry;
    obs.inbox = std::move(inboxes[r.id]);
    obs.orders = orders;
    r.command = control::control_step(params, r.controller, obs, r.telemetry);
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
