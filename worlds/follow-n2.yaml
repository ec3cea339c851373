# Two robots: robot 2 follows robot 1 (the conductor, driving straight) at a camangle set by the
# custom formation `pair` (override with --set formation.custom.0.right_camangles_deg.0=45).
# Robot 2 starts 1.5 m from its friend along the camangle direction with a random heading.
name: follow-n2
physics: {step_hz: 240}
duration: {conductor_travel_m: 12.0, max_sim_s: 30}
robot_model: ../models/pioneer2dx/pioneer2dx.yaml
robots:
  list:
    - {id: 1, pose: {x: -4.0, y: 0.0, yaw_deg: 0}}
    - {id: 2, pose: {x: -5.5, y: 0.0, yaw_deg: 0}, heading_random_deg: 60}
formation:
  initial: pair
  d_desired_m: 0.7
  custom:
    - {name: pair, centred: false, right_camangles_deg: [0]}
