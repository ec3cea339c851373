# Every section of the world format, with values away from the defaults.
name: full-test
physics: {step_hz: 480, solver_iterations: 20}
duration: {conductor_travel_m: 12.5, max_sim_s: 90}
floor: {size_m: [30, 10], albedo: [0.5, 0.4, 0.3]}
lights:
  ambient: {color: [0.9, 0.9, 1.0], intensity: 0.25}
  directional:
    - {direction: [-0.3, 0.2, -1.0], color: [1, 0.97, 0.9], intensity: 0.8, shadows: true}
    - direction: [0, 0, -1]
      intensity: 0.2
obstacles:
  - box: {size_m: [2, 1, 0.5], pose: {x: 3, y: -1, yaw_deg: 90}, albedo: [0.2, 0.3, 0.4]}
  - cylinder: {radius_m: 0.3, height_m: 1.2, pose: {x: -2, y: 2}}
  - mesh: {file: ../meshes/crate.obj, pose: {x: 5, y: 0, yaw_deg: -45}}
robot_model: ../robot/test_robot.yaml
robots:
  ids: [3, 1, 2]
  start: {layout: line, spacing_m: 0.8, origin: {x: 1.0, y: 0.5}, heading_deg: 90, heading_random_deg: 30}
camera:
  width: 320
  height: 240
  hfov_deg: 60
  rate_hz: 20
  pan_max_deg: 90
  pan_speed_max_deg_s: 45
  near_m: 0.1
  far_m: 25
laser: {fov_deg: 270, beams: 271, range_m: 10, rate_hz: 20}
controller:
  rate_hz: 20
  conductor_speed_m_s: 0.25
  follower_speed_max_m_s: 0.5
  rspeed_max_deg_s: 90
  k_bearing: 1.2
  k_distance: 0.8
  aheadbuffer_high_factor: 0.8
  lookahead_horizon_s: 1.5
  k_avoid: 0.9
  out_of_place_long_s: 4
  sonar_stop_m: 0.3
  turn_clearance_margin_m: 0.05
  chase_commit_s: 1.5
  heading_return_gain: 0.7
  dead_zone: true
  dead_zone_m: 0.08
  regain: {enabled: true, window_deg: 6, turn_max_s: 3}
radio:
  heartbeat_hz: 4
  conductor_msg_hz: 1
  loss: 0.1
  latency_s: 0.05
  range_m: 6
  timeout_s: 1.5
  obstacle_broadcast: true
formation:
  initial: zigzag
  d_desired_m: 0.9
  custom:
    - {name: zigzag, centred: false, right_camangles_deg: [30, -30]}
    - name: arrow
      centred: true
      left_camangles_deg: [-45]
      right_camangles_deg: [45, 60]
evaluation: {eps_d1_frac: 0.2, eps_d2_frac: 0.15, eps_a_deg: 5}
events:
  - {at_conductor_travel_m: 3.0, switch_to: arrow}
  - {at_time_s: 20, remove: 2}
removal: remove
perception: vision
