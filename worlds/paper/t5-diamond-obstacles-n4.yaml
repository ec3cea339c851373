# Paper Table 5 (obstacle avoidance, N = 4), row "diamond, obstacles": ft2(1) 2.7 m, ft2(2) 11.5 m.
# 4 robots in a diamond cross a field of 7 robot-sized obstacles and re-form after it.
# Fredslund & Mataric, "Robot Formations Using Only Local Sensing and Control", section 4.1
# (Player/Stage); the reference numbers are in data/paper-tables.json.
name: t5-diamond-obstacles-n4
physics: {step_hz: 240, solver_iterations: 10}
duration: {conductor_travel_m: 19.0, max_sim_s: 150}
floor: {size_m: [40, 12], albedo: [0.55, 0.55, 0.55]}
lights:
  ambient: {color: [1, 1, 1], intensity: 0.35}
  directional:
    - {direction: [-0.3, 0.2, -1.0], color: [1, 0.97, 0.9], intensity: 0.9, shadows: false}
obstacles:
  # 7 robot-sized boxes, 0.5 m tall, at fixed, irregular places between x = -3 and +3,
  # |y| <= 1.2, centres at least 1.0 m apart; two of them close to the conductor's path (y = 0).
  # Their footprint follows the robot model: 10/11 of its robot-size, i.e. 0.4 x 0.4 m for the
  # Pioneer (robot-size 0.44 m; the size these boxes had before they followed the robot) and
  # 0.227 x 0.227 m for the paper's 25 cm robot (--set robot_model=../../models/paper-25cm/paper-25cm.yaml).
  - box: {size_m: [0.4, 0.4, 0.5], footprint_robot_sizes: [0.9090909090909092, 0.9090909090909092], pose: {x: -2.8, y: 0.9, yaw_deg: 15}, albedo: [0.8, 0.8, 0.75]}
  - box: {size_m: [0.4, 0.4, 0.5], footprint_robot_sizes: [0.9090909090909092, 0.9090909090909092], pose: {x: -2.0, y: -0.1, yaw_deg: 40}, albedo: [0.8, 0.8, 0.75]}
  - box: {size_m: [0.4, 0.4, 0.5], footprint_robot_sizes: [0.9090909090909092, 0.9090909090909092], pose: {x: -1.1, y: 1.0, yaw_deg: 0}, albedo: [0.8, 0.8, 0.75]}
  - box: {size_m: [0.4, 0.4, 0.5], footprint_robot_sizes: [0.9090909090909092, 0.9090909090909092], pose: {x: -0.6, y: -0.9, yaw_deg: 25}, albedo: [0.8, 0.8, 0.75]}
  - box: {size_m: [0.4, 0.4, 0.5], footprint_robot_sizes: [0.9090909090909092, 0.9090909090909092], pose: {x: 0.4, y: 0.2, yaw_deg: 60}, albedo: [0.8, 0.8, 0.75]}
  - box: {size_m: [0.4, 0.4, 0.5], footprint_robot_sizes: [0.9090909090909092, 0.9090909090909092], pose: {x: 1.5, y: -0.6, yaw_deg: 10}, albedo: [0.8, 0.8, 0.75]}
  - box: {size_m: [0.4, 0.4, 0.5], footprint_robot_sizes: [0.9090909090909092, 0.9090909090909092], pose: {x: 2.6, y: 0.8, yaw_deg: 35}, albedo: [0.8, 0.8, 0.75]}
robot_model: ../../models/pioneer2dx/pioneer2dx.yaml
# In chain order, abreast: ids 1..4 from left (+y) to right, 1.0 m apart. The conductor
# (id 3, the middle robot) starts at (-9.5, 0) heading +x, so the 19 m course ends at
# (+9.5, 0); the runner keeps its heading, the seed draws the others' in +-60 deg.
robots:
  ids: [1, 2, 3, 4]
  start: {layout: line, spacing_m: 1.0, origin: {x: -9.5, y: 0.5}, heading_deg: 0, heading_random_deg: 60}
camera: {width: 160, height: 120, hfov_deg: 48.8, rate_hz: 10, pan_max_deg: 100, pan_speed_max_deg_s: 80}
laser: {fov_deg: 180, beams: 181, range_m: 8.0, rate_hz: 10}
controller: {rate_hz: 10, conductor_speed_m_s: 0.3, follower_speed_max_m_s: 0.6}
radio: {heartbeat_hz: 5, conductor_msg_hz: 2, loss: 0.0, latency_s: 0.0, range_m: 0, timeout_s: 1.0}
formation: {initial: diamond, d_desired_m: 0.7}
evaluation: {eps_d1_frac: 0.10, eps_d2_frac: 0.10, eps_a_deg: 3.6}
events: []
perception: vision
