name: obstacles
robot_model: ../../robot/test_robot.yaml
robots: {ids: [1], start: {layout: line}}
obstacles:
  - box: {size_m: [1, 1, 1]}
    cylinder: {radius_m: 1}
  - sphere: {radius_m: 1}
  - mesh: {file: nothere.obj}
