name: robots-both
robot_model: ../../robot/test_robot.yaml
robots:
  ids: [1, 2]
  list: [{id: 3, pose: {x: 0, y: 0}}]
