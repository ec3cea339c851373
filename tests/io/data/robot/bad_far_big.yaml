# A far body larger than the body: big_far.obj reaches past test_robot.obj's body.
name: bad_far_big_bot
visual_mesh: test_robot.obj
far_visual:
  mesh: big_far.obj
  below_px: 8
