name: unknown-key
robot_model: ../../robot/test_robot.yaml
robots: {ids: [1], start: {layout: line}}
camera:
  width: 160
  widht: 320
