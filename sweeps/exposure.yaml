# Auto exposure with lag against uneven light: the exposure's adaptation speeds (up and down,
# EV/s) x ambient light x the detector's mask x both perception paths, on the demo diamond.
# Each camera meters its whole frame: as its head turns between floor, sky and robots the
# metered mean changes and the exposure follows at these speeds. The oracle ignores pixels, so
# its rows are the same seeds without the camera.
#   formsim sweep sweeps/exposure.yaml -j 2 --out results/sweep-exposure
name: exposure
worlds: [../worlds/demo-diamond-n4.yaml]
seeds: 2
set: {duration.max_sim_s: 60, camera.effects.auto_exposure.enabled: true}
factors:
  camera.effects.auto_exposure.up_ev_s: [0.5, 4]
  camera.effects.auto_exposure.down_ev_s: [0.5, 4]
  lights.ambient.intensity: [0.2, 0.35]
  detector.mask: [threshold, hysteresis]
  perception: [vision, oracle]
