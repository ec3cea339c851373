# Camera read noise against formation keeping: 5 noise levels x both perception paths x 5 seeds
# on the demo diamond. The oracle ignores pixels, so its rows are the noise-free reference of the
# same seeds, run beside the pixel pipeline.
#   formsim sweep sweeps/noise.yaml -j 2 --out results/sweep-noise
name: noise
worlds: [../worlds/demo-diamond-n4.yaml]
seeds: 5
set: {duration.max_sim_s: 60}
factors:
  camera.effects.read_noise_dn: [0, 10, 20, 30, 40]
  perception: [vision, oracle]
