name: bad-faults
robot_model: ../../robot/test_robot.yaml
robots: {ids: [1, 2], start: {layout: line}}
events:
  - {at_time_s: 1, fault: {kind: blackout, duration_s: 3}}
  - {at_time_s: 1, fault: {robots: [1], duration_s: 3}}
  - {at_time_s: 1, fault: {kind: pan_stuck}}
  - {at_time_s: 1, fault: {kind: motor_failure}}
  - {at_time_s: 1, fault: {kind: radio_partition, robots: [1], duration_s: 1}}
  - {at_time_s: 1, fault: {kind: laser_failure, wheel: left, groups: [[1]], duration_s: 0}}
  - {at_time_s: 1, fault: {kind: motor_failure, wheel: middle, robots: [9, 0, 1, 1]}}
  - {at_time_s: 1, fault: {kind: radio_partition, groups: [[1, 2], [1], [], 3], duration_s: 1}}
  - {at_time_s: 1, fault: {kind: radio_jamming, robots: [], duration_s: 1, when: 3}}
  - {at_time_s: 1, fault: 5}
  - {at_time_s: 1, switch_to: line, fault: {kind: radio_jamming, duration_s: 1}}
