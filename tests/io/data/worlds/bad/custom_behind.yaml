name: custom-behind
robot_model: ../../robot/test_robot.yaml
robots: {ids: [1, 2, 3], start: {layout: line}}
formation:
  initial: bad
  custom:
    - {name: bad, right_camangles_deg: [45, 120], left_camangles_deg: [-45]}
    - name: worse
      centred: true
      left_camangles_deg: [-30, -95]
      right_camangles_deg: [30]
    - {name: fine, centred: false, right_camangles_deg: [90, -90]}
events:
  - {at_time_s: 1, switch_to: worse}
