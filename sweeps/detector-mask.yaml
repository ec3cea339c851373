# The two detector masks under camera read noise, with and without the noise filters: is the
# hysteresis mask (detector.mask, docs/world-format.md) good enough to be the default? Vision
# only, 5 seeds, the demo diamond. Its table is in sweeps/README.md.
#   formsim sweep sweeps/detector-mask.yaml -j 2 --out results/sweep-detector-mask
name: detector-mask
worlds: [../worlds/demo-diamond-n4.yaml]
seeds: 5
set: {duration.max_sim_s: 60, perception: vision}
factors:
  camera.effects.read_noise_dn: [0, 20, 40]
  detector.open_px: [0, 2]
  detector.median_px: [0, 3]
  detector.mask: [threshold, hysteresis]
