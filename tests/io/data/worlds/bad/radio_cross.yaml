name: radio-cross
robot_model: ../../robot/test_robot.yaml
robots: {ids: [1], start: {layout: line}}
controller: {rate_hz: 10}
radio: {heartbeat_hz: 20, conductor_msg_hz: 12, timeout_s: 0.05}
