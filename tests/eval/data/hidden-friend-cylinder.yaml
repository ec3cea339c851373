# Robot 2's friend (robot 1, the conductor, standing still) is hidden from robot 2's start by a
# round obstacle between them on the line of sight: robot 2 must move to see it.
name: hidden-friend-cylinder
physics: {step_hz: 240}
duration: {conductor_travel_m: 100.0, max_sim_s: 40}
robot_model: ../../../models/pioneer2dx/pioneer2dx.yaml
obstacles:
  - cylinder: {radius_m: 0.35, height_m: 0.8, pose: {x: -1.2, y: 0.0}}
robots:
  list:
    - {id: 1, pose: {x: 0.0, y: 0.0, yaw_deg: 0}}
    - {id: 2, pose: {x: -2.6, y: 0.0, yaw_deg: 0}}
controller: {conductor_speed_m_s: 0.0}
formation:
  initial: pair
  d_desired_m: 0.7
  custom:
    - {name: pair, centred: false, right_camangles_deg: [0]}
