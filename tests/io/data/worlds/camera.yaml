# Every camera, light, appearance and oracle key of the camera-realism issue.
name: camera
robot_model: ../robot/test_robot.yaml
robots:
  ids: [1, 2]
  start: {layout: line}
camera:
  fx_px: 200
  fy_px: 190
  principal_point_px: [81.5, 58]
  ptz: {mode: velocity, accel_max_deg_s2: 200, command_latency_s: 0.05,
        encoder_resolution_deg: 0.1, backlash_deg: 0.5, k_velocity: 3}
  effects:
    distortion: {k1: -0.2, k2: 0.05, k3: 0.01, p1: 0.001, p2: -0.002}
    exposure_ev: 0.5
    gain: 1.2
    white_balance: [1.1, 1.0, 0.9]
    vignetting: 0.3
    gamma: 2.2
    read_noise_dn: 8
    shot_noise_dn_per_dn: 0.5
    salt_pepper_prob: 0.001
    defocus_sigma_px: 0.8
    exposure_time_s: 0.02
    jpeg_quality: 75
    frame_drop_prob: 0.1
    latency_frames: 2
lights:
  point:
    - {position: [1, 2, 3], color: [1, 0.5, 0.25], intensity: 2, falloff_m: 4}
    - {position: [0, 0, 2]}
appearance:
  marker: {hues_deg: [60, 180, 300], hue_offset_deg: -10, saturation: 0.6, value: 0.8,
           scale: 1.5, specular: 0.1, shininess: 8}
perception: oracle
oracle: {range_max_m: 6, min_visible_fraction: 0.1, occlusion_samples: 12}
detector: {hue_tolerance_deg: 10, saturation_min: 120, value_min: 40, area_min_px: 5,
           median_px: 3, open_px: 2}
