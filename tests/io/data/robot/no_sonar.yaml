# Only the required keys: no sonar section, so the robot has no sonar.
name: no_sonar_bot
visual_mesh: test_robot.obj
