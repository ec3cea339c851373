# Lighting against formation keeping: ambient x key-light intensity x shadows, 3 seeds each
# (3 x 3 x 2 x 3 = 54 runs) on the demo diamond.
#   formsim sweep sweeps/lighting.yaml -j 2 --out results/sweep-lighting
name: lighting
worlds: [../worlds/demo-diamond-n4.yaml]
seeds: 3
set: {duration.max_sim_s: 60}
factors:
  lights.ambient.intensity: [0.15, 0.35, 0.6]
  lights.directional.0.intensity: [0.3, 0.9, 1.5]
  lights.directional.0.shadows: [false, true]
