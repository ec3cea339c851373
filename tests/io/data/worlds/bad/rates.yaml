name: rates
physics: {step_hz: 240}
robot_model: ../../robot/test_robot.yaml
robots: {ids: [1], start: {layout: line}}
camera: {rate_hz: 5}
controller: {rate_hz: 7}
