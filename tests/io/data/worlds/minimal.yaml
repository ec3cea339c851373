# Only the required keys: everything else takes its default.
name: minimal
robot_model: ../robot/test_robot.yaml
robots:
  ids: [1, 2, 3, 4]
  start: {layout: line}
