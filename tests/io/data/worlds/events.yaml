# Every trigger and every action of events, with each form of remove.
name: events-test
robot_model: ../robot/test_robot.yaml
robots:
  ids: [1, 2, 3, 4, 5]
  start: {layout: line}
formation:
  initial: line
  custom:
    - {name: hook, centred: false, right_camangles_deg: [30, 0]}
events:
  - {at_conductor_travel_m: 2.5, switch_to: wedge}
  - {at_time_s: 10, switch_to: hook}
  - {at_conductor_travel_m: 4, remove: 3}
  - {at_conductor_travel_m: 5, remove: conductor}
  - {at_conductor_travel_m: 6, remove: "peripheral:2"}
  - at_time_s: 12.5
    add: {id: 9, pose: {x: -3, y: 1.5, yaw_deg: 90}, heading_random_deg: 30}
  - {at_time_s: 14, add: {id: 7, pose: {x: -4}}}
  - at_conductor_travel_m: 8
    remove: [1, conductor, peripheral:1, 9]
  - {at_time_s: 0, conductor_speed_m_s: 0.45}
  - {at_conductor_travel_m: 0, conductor_speed_m_s: 0}
removal: inert
