name: radio
robot_model: ../../robot/test_robot.yaml
robots: {ids: [1], start: {layout: line}}
radio:
  heartbeat_hz: 0
  conductor_msg_hz: -1
  loss: 1.5
  latency_s: -0.1
  range_m: -1
  timeout_s: 0
  power_dbm: 20
