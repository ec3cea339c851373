name: bad_sonar_bot
visual_mesh: test_robot.obj
sonar:
  range_min_m: 0
  ring: {position_m: [0.1, 0.0, 0.2], yaw_deg: 0}
