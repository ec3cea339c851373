name: syntax
robot_model: ../../robot/test_robot.yaml
floor: {size_m: [40, 12], albedo: [0.5, 0.5, 0.5]
robots: {ids: [1], start: {layout: line}}
