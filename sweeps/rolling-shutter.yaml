# The CMOS rolling shutter against formation keeping: readout time x the pan unit's speed limit x
# both perception paths, on the demo diamond. A follower's head slewing at omega skews its friend's
# marker by omega x readout x fx pixels from the first row to the last; the oracle ignores pixels,
# so its rows are the same seeds without the skew.
#   formsim sweep sweeps/rolling-shutter.yaml -j 2 --out results/sweep-rolling-shutter
name: rolling-shutter
worlds: [../worlds/demo-diamond-n4.yaml]
seeds: 2
set: {duration.max_sim_s: 60, camera.effects.rolling_shutter.bands: 8}
factors:
  camera.effects.rolling_shutter.readout_s: [0, 0.03, 0.08]
  camera.pan_speed_max_deg_s: [40, 160]
  perception: [vision, oracle]
