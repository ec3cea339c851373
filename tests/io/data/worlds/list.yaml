name: list-test
robot_model: ../robot/test_robot.yaml
lights:
  directional: []
robots:
  list:
    - {id: 5, pose: {x: 1, y: 2, yaw_deg: 180}}
    - {id: 2, pose: {x: -1, y: 0.5}, heading_random_deg: 45}
