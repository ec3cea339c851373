# Lighting against formation keeping: ambient x key-light (sun) intensity x shadows x both
# perception paths, 3 seeds each on the demo diamond. The ambient levels bracket where the
# marker's unlit side falls below the detector's value threshold (50 of 255 at 0.9 albedo).
#   formsim sweep sweeps/lighting.yaml -j 2 --out results/sweep-lighting
name: lighting
worlds: [../worlds/demo-diamond-n4.yaml]
seeds: 3
set: {duration.max_sim_s: 60}
factors:
  lights.ambient.intensity: [0.1, 0.2, 0.25, 0.35, 0.6]
  lights.directional.0.intensity: [0.3, 0.9, 1.5]
  lights.directional.0.shadows: [false, true]
  perception: [vision, oracle]
