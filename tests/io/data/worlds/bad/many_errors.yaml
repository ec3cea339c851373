name: many
physics: {step_hz: fast}
robot_model: ../../robot/test_robot.yaml
robots:
  ids: [1, 1]
  start: {layout: line}
camera:
  width: 8
  colour: red
formation: {initial: blob}
perception: stage
