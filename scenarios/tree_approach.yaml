# Tree approach (Godaliyadda et al., "A Sense and Avoid Algorithm using Surround Stereo Vision for Drones", Example 1): a textured tree stands on the straight line
# to a waypoint 10 m ahead. The SAA must see it with the front pair, keep it out
# of the 1.5 m safety bubble, and still reach the waypoint.
#
# Why these numbers. A threat is a probable object inside the bubble s = 1.5 m, and
# an object needs two frames to become probable (the temporal filter has nothing to
# match in its first frame). At 10 Hz perception and 50 ms latency the drone reacts
# at most 2 T_frame + latency = 0.25 s after the trunk's cells enter the bubble; at
# 1.5 m/s it closes 0.38 m in that time and needs 0.14 m more to stop at 8 m/s^2,
# so it turns away with about 1.0 m between its centre and the nearest cell centre,
# while contact needs 0.18 m (trunk) + 0.50 m (rotor tips) = 0.68 m.
name: tree_approach
world: ../models/worlds/tree.xml
vehicle: ../models/m100.yaml
start: {position: [0, 0, 2]}
mission:
  waypoints: [[10, 0, 2]]
  cruise_speed_mps: 1.5
  max_accel_mps2: 1.5
  goal_tolerance_m: 0.3
duration_s: 20
seed: 7
saa:
  enabled: true
  perception_hz: 10
  latency_s: 0.05
# The tree is placed where the world has it (6 m along the line, on it); each run
# draws it up to 0.5 m along and 0.15 m across (`vary:`; a single `saa_sim run` draws
# as the batch's first repeat, and --set encounter.along_m=6 --set encounter.cross_m=0
# flies the paper's geometry).
encounter: {kind: place, object: tree, along_m: 6, cross_m: 0}
vary:
  - {key: encounter.along_m, range: [5.5, 6.5]}
  - {key: encounter.cross_m, range: [-0.15, 0.15]}
pass: {no_collision: true, reach_goal: true}
