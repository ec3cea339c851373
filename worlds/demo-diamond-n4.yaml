# The default experiment: 4 Pioneers form a diamond with vision in the loop (./scripts/demo).
name: demo-diamond-n4
physics: {step_hz: 240, solver_iterations: 10}
duration: {conductor_travel_m: 8.0, max_sim_s: 60}
floor: {size_m: [40, 12], albedo: [0.55, 0.55, 0.55]}
lights:
  ambient: {color: [1, 1, 1], intensity: 0.35}
  directional:
    - {direction: [-0.3, 0.2, -1.0], color: [1, 0.97, 0.9], intensity: 0.9, shadows: false}
obstacles: []
robot_model: ../models/pioneer2dx/pioneer2dx.yaml
robots:
  ids: [1, 2, 3, 4]
  start: {layout: line, spacing_m: 0.9, origin: {x: -6.0, y: 0.0}, heading_deg: 0, heading_random_deg: 30}
camera: {width: 160, height: 120, hfov_deg: 48.8, rate_hz: 10, pan_max_deg: 100, pan_speed_max_deg_s: 80}
laser: {fov_deg: 180, beams: 181, range_m: 8.0, rate_hz: 10}
controller: {rate_hz: 10, conductor_speed_m_s: 0.3, follower_speed_max_m_s: 0.6}
formation: {initial: diamond, d_desired_m: 0.7}
evaluation: {eps_d1_frac: 0.10, eps_d2_frac: 0.10, eps_a_deg: 3.6}
perception: vision
