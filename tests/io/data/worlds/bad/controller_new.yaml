name: controller-new
robot_model: ../../robot/test_robot.yaml
robots: {ids: [1], start: {layout: line}}
controller:
  aheadbuffer_high_factor: -1
  lookahead_horizon_s: 0
  k_avoid: -0.1
  out_of_place_long_s: 0
  sonar_stop_m: -1
  heading_return_gain: -0.5
  dead_zone: yes
  dead_zone_m: -0.01
  regain: {speed_m_s: 0, turns: 2}
