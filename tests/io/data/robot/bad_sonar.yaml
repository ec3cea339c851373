name: bad_sonar_bot
visual_mesh: test_robot.obj
sonar:
  range_min_m: 0.5
  range_max_m: 0.4
  ring:
    - {position_m: [0.1, 0.0], yaw_deg: 0}
    - {position_m: [0.1, 0.0, 0.2]}
    - {position_m: [0.1, 0.0, 0.2], yaw_deg: left, pitch_deg: 5}
    - 12
