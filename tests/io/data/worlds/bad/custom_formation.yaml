name: custom-formation
robot_model: ../../robot/test_robot.yaml
robots: {ids: [1, 2], start: {layout: line}}
formation:
  initial: hook
  custom:
    - {name: hook, centred: false, left_camangles_deg: [10], right_camangles_deg: [200]}
    - {name: hook, right_camangles_deg: []}
