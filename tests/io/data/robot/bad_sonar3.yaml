name: bad_sonar_bot
visual_mesh: test_robot.obj
sonar: {range_max_m: 0.1}
