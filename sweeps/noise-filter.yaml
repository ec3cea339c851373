# The detector's noise filters against camera read noise: does a mask opening or a median blur
# buy back what noise takes from the pixel pipeline? Vision only, 5 seeds, the demo diamond.
#   formsim sweep sweeps/noise-filter.yaml -j 2 --out results/sweep-noise-filter
name: noise-filter
worlds: [../worlds/demo-diamond-n4.yaml]
seeds: 5
set: {duration.max_sim_s: 60}
factors:
  camera.effects.read_noise_dn: [20, 30, 40]
  detector.open_px: [0, 2, 3]
  detector.median_px: [0, 3]
