# Static campaign, a forest: the six trees of models/worlds/forest.xml (gaps of at
# least 3.6 m) on the way to a goal 20 m ahead, with the first tree placed on the
# path, 4-7 m along it and up to 0.3 m to either side, while cruising at 1-4 m/s
# (max_accel_mps2 4, so the leg reaches 4 m/s). 30 s leaves a slow detour time.
name: static_forest
world: ../../models/worlds/forest.xml
vehicle: ../../models/m100.yaml
start: {position: [0, 0, 2]}
mission:
  waypoints: [[20, 0, 2]]
  cruise_speed_mps: 2.0
  max_accel_mps2: 4.0
  goal_tolerance_m: 0.3
duration_s: 30
seed: 301
saa:
  enabled: true
  perception_hz: 10
  latency_s: 0.05
vary:
  - {key: mission.cruise_speed_mps, range: [1, 4]}
encounter:
  kind: place
  object: tree0
  along_m: [4, 7]
  cross_m: [-0.3, 0.3]
pass: {no_collision: true, reach_goal: true}
