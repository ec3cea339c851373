name: missing-robot-file
robot_model: no/such/robot.yaml
robots: {ids: [1], start: {layout: chain}}
