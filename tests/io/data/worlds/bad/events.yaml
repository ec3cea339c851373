name: bad-events
robot_model: ../../robot/test_robot.yaml
robots: {ids: [1, 2, 3, 4], start: {layout: line}}
formation:
  custom:
    - {name: hook, centred: false, right_camangles_deg: [30]}
events:
  - {switch_to: line}
  - {at_conductor_travel_m: 1, at_time_s: 2, switch_to: line}
  - {at_time_s: 3}
  - {at_time_s: 4, switch_to: hook, remove: 1}
  - {at_time_s: 5, switch_to: triangle}
  - {at_time_s: 6, remove: 8}
  - {at_time_s: 7, add: {id: 2, pose: {x: 0}}}
  - {at_time_s: 8, add: {id: 6, pose: {x: 0}}}
  - {at_time_s: 9, add: {id: 6, pose: {x: 1}}}
  - {at_time_s: 10, remove: peripheral:0}
  - {at_time_s: 11, remove: [leader, 6, 0, peripheral:x, 6]}
  - {at_conductor_travel_m: -1, conductor_speed_m_s: -0.2}
  - {at_time_s: 12, remove: []}
  - {at_time_s: 13, add: {pose: {x: 0}}, when: later}
  - 5
  - {at_time_s: 14, remove: 10}
  - {at_time_s: 15, add: {id: 10, pose: {x: 2}}}
  - {at_time_s: 16, remove: peripheral:6}
  - {at_time_s: 17, remove: {id: 1}}
removal: vanish
