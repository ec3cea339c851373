# Scheduled faults against the paper's algorithm: one fault per level, each striking at t = 30 s
# (the diamond formed at ft2 ~ 2.6 m, ~9 s) on the Table 1 diamond, 5 seeds. The first level never
# fires (its trigger lies past the trial's end): the fault-free reference of the same seeds.
# Robot 3 is the conductor, 4 the rightmost follower; see docs/world-format.md, "events".
#   formsim sweep sweeps/faults.yaml -j 2 --out results/sweep-faults
name: faults
worlds: [../worlds/paper/t1-diamond-n4.yaml]
seeds: 5
factors:
  events.0:
    - {at_time_s: 1000, fault: {kind: radio_jamming, duration_s: 1}}
    - {at_time_s: 30, fault: {kind: camera_blackout, robots: [4], duration_s: 5}}
    - {at_time_s: 30, fault: {kind: frozen_frame, robots: [4], duration_s: 5}}
    - {at_time_s: 30, fault: {kind: laser_failure, duration_s: 5}}
    - {at_time_s: 30, fault: {kind: pan_stuck, robots: [4], duration_s: 5}}
    - {at_time_s: 30, fault: {kind: motor_failure, robots: [4], wheel: left, duration_s: 5}}
    - {at_time_s: 30, fault: {kind: motor_failure, robots: [4], wheel: left}}
    - {at_time_s: 30, fault: {kind: radio_partition, groups: [[1, 2], [3, 4]], duration_s: 5}}
    - {at_time_s: 30, fault: {kind: radio_jamming, duration_s: 5}}
