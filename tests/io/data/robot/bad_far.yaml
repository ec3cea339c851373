# A far body that is the full mesh (it has a marker and a ptz part), and a size of 0 px.
name: bad_far_bot
visual_mesh: test_robot.obj
far_visual:
  mesh: test_robot.obj
  below_px: 0
