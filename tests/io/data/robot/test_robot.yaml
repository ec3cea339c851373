# A small robot for the io tests; every key of the robot format, none at its default.
name: test_bot
visual_mesh: test_robot.obj
far_visual:
  mesh: test_robot_far.obj
  below_px: 6
chassis:
  size_m: [0.40, 0.30, 0.15]
  center_m: [-0.05, 0.0, 0.12]
  mass_kg: 7.5
wheels:
  radius_m: 0.08
  width_m: 0.05
  mass_kg: 0.4
  track_m: 0.30
  friction: 0.9
  max_torque_nm: 6.0
caster:
  radius_m: 0.025
  center_m: [-0.18, 0.0, 0.025]
  mass_kg: 0.1
limits:
  max_speed_m_s: 1.2
  max_rspeed_deg_s: 180
sensors:
  camera_mount_m: [0.12, 0.0, 0.35]
  laser_mount_m: [0.15, 0.0, 0.18]
sonar:
  range_min_m: 0.2
  range_max_m: 4.0
  ring:
    - {position_m: [0.15, 0.10, 0.2], yaw_deg: 45}
    - position_m: [0.15, -0.10, 0.2]
      yaw_deg: -45
    - {position_m: [-0.15, 0.0, 0.2], yaw_deg: 270}   # wraps to -90
