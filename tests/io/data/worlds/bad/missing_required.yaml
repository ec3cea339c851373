# robot_model is missing, and so is robots.start
name: missing
robots:
  ids: [1, 2]
