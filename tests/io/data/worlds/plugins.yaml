# Robots with their own controller or detector (controller.robots, detector.robots).
name: plugins
robot_model: ../robot/test_robot.yaml
robots:
  ids: [1, 2, 3]
  start: {layout: line}
controller:
  rate_hz: 10
  robots:
    2: {plugin: ../plugins/libdummy.so, params: {gain: 1.5, name: left, on: true, empty: ""}}
    3:
      python: ../plugins/follow.py
    7: {plugin: ../plugins/libdummy.so}
detector:
  hue_tolerance_deg: 10
  robots:
    2: {plugin: ../plugins/libdummy.so}
events:
  - {at_time_s: 5, add: {id: 7, pose: {x: 0, y: 0}}}
