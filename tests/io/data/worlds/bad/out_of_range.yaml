name: out-of-range
robot_model: ../../robot/test_robot.yaml
robots: {ids: [1], start: {layout: line}}
camera: {width: 4, height: 120}
