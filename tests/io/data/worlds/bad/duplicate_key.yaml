name: dup-key
robot_model: ../../robot/test_robot.yaml
robots: {ids: [1], start: {layout: line}}
camera:
  width: 160
  height: 120
  width: 320
