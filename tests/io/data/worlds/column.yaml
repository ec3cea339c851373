name: column-test
robot_model: ../robot/test_robot.yaml
robots:
  ids: [4, 2, 7]
  start: {layout: column, spacing_m: 1.5, origin: {x: 2, y: -1}, heading_deg: -30}
formation: {initial: column}
