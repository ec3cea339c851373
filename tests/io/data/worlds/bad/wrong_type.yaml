name: wrong-type
robot_model: ../../robot/test_robot.yaml
robots: {ids: [1], start: {layout: line}}
camera:
  hfov_deg: abc
