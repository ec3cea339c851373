name: bad-camera
robot_model: ../../robot/test_robot.yaml
robots: {ids: [1, 2], start: {layout: line}}
camera:
  hfov_deg: 50
  fx_px: 200
  principal_point_px: [500, 60]
  ptz: {mode: servo, accel_max_deg_s2: 10, backlash_deg: 20}
  effects:
    distortion: {k1: 3}
    read_noise_dn: -1
    jpeg_quality: 101
    blur: 2
lights:
  point: [{color: [1, 1, 1]}]
appearance:
  marker: {saturation: 2}
oracle: {occlusion_samples: 0}
detector: {median_px: 4, open_px: 16}
