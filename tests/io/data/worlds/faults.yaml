name: faults
robot_model: ../robot/test_robot.yaml
robots: {ids: [1, 2, 3, 4], start: {layout: line}}
events:
  - {at_time_s: 1, fault: {kind: camera_blackout, robots: [2, 3], duration_s: 3}}
  - {at_conductor_travel_m: 2, fault: {kind: frozen_frame, robots: 4, duration_s: 0.5}}
  - {at_time_s: 2, fault: {kind: laser_failure, duration_s: 1}}
  - {at_time_s: 3, fault: {kind: pan_stuck, robots: [1], duration_s: 2}}
  - {at_time_s: 4, fault: {kind: motor_failure, robots: [2], wheel: right}}
  - {at_time_s: 5, fault: {kind: motor_failure, wheel: left, duration_s: 1.5}}
  - {at_time_s: 6, fault: {kind: radio_partition, groups: [[1, 2], [3, 4]], duration_s: 2}}
  - {at_time_s: 7, fault: {kind: radio_jamming, duration_s: 4}}
  - {at_time_s: 8, add: {id: 9, pose: {x: 1}}}
  - {at_time_s: 9, fault: {kind: radio_jamming, robots: [9], duration_s: 1}}
