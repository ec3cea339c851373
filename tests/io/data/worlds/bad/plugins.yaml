name: bad-plugins
robot_model: ../../robot/test_robot.yaml
robots:
  ids: [1, 2, 3]
  start: {layout: line}
controller:
  robots:
    1: {plugin: ../../plugins/libdummy.so, python: ../../plugins/follow.py}
    2: {plugin: nothing.so}
    3: {plugin: ../../plugins/libdummy.so, params: {nested: {a: 1}, list: [1, 2], ok: 3}}
    9: {plugin: ../../plugins/libdummy.so}
    x: {plugin: ../../plugins/libdummy.so}
    4: {params: {a: 1}}
detector:
  robots:
    1: {python: ../../plugins/follow.py}
    2: {plugin: ../../plugins, gain: 3}
