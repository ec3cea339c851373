name: bad_bot
visual_mesh: test_robot.obj
chassis:
  size_m: [0.4, 0.3]
  mass_kg: heavy
wheels:
  radius_m: -0.08
  tyre: soft
limits:
  max_rspeed_deg_s: 0
