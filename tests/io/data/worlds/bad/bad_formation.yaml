name: bad-formation
robot_model: ../../robot/test_robot.yaml
robots: {ids: [1, 2], start: {layout: line}}
formation:
  initial: triangle
