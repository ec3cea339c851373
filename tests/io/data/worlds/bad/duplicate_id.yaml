name: dup-id
robot_model: ../../robot/test_robot.yaml
robots:
  ids: [1, 2, 3, 2]
  start: {layout: line}
