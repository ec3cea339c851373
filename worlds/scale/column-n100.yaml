# Scale world (issue 14): 100 robots are to form a column and hold it for a 20 m course, the
# paper's column (t2-column-n6) with 100 robots. The built-in palette has 10 hues, so with one
# band ids would repeat every 10 and a follower could take another robot for its friend: the
# markers here have two bands (appearance.marker.bands: 2), which gives 110 ids markers of their
# own. It measures how the harness scales with the robot count (benchmarks/trial_bench); it is
# not a paper experiment. The robots start one behind the other, 0.9 m apart along -x from the
# conductor (id 1) at the origin, headings drawn per seed in +-45 deg, so each has to turn onto
# its friend and close up to the 0.7 m spacing.
# It does not form yet (issue 14): the tail has 19.8 m to close at 0.3 m/s over the conductor,
# at least 66 s against this 20 m course's 67 s, and even over 40 m
# (--set duration.conductor_travel_m=40 --set duration.max_sim_s=300, seeds 1 and 2) the last 15
# or so links were still swinging at the end, with 303 and 337 robot-robot contact onsets.
name: column-n100
physics: {step_hz: 240, solver_iterations: 10}
duration: {conductor_travel_m: 20.0, max_sim_s: 150}
floor: {size_m: [220, 16], albedo: [0.55, 0.55, 0.55]}
lights:
  ambient: {color: [1, 1, 1], intensity: 0.35}
  directional:
    - {direction: [-0.3, 0.2, -1.0], color: [1, 0.97, 0.9], intensity: 0.9, shadows: false}
obstacles: []
robot_model: ../../models/pioneer2dx/pioneer2dx.yaml
robots:
  ids: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63, 64, 65, 66, 67, 68, 69, 70, 71, 72, 73, 74, 75, 76, 77, 78, 79, 80, 81, 82, 83, 84, 85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95, 96, 97, 98, 99, 100]
  start: {layout: column, spacing_m: 0.9, origin: {x: 0.0, y: 0.0}, heading_deg: 0, heading_random_deg: 45}
camera: {width: 160, height: 120, hfov_deg: 48.8, rate_hz: 10, pan_max_deg: 100, pan_speed_max_deg_s: 80}
laser: {fov_deg: 180, beams: 181, range_m: 8.0, rate_hz: 10}
controller: {rate_hz: 10, conductor_speed_m_s: 0.3, follower_speed_max_m_s: 0.6}
radio: {heartbeat_hz: 5, conductor_msg_hz: 2, loss: 0.0, latency_s: 0.0, range_m: 0, timeout_s: 1.0}
formation: {initial: column, d_desired_m: 0.7}
evaluation: {eps_d1_frac: 0.10, eps_d2_frac: 0.10, eps_a_deg: 3.6}
events: []
perception: vision
appearance:
  marker: {bands: 2}
