# Forest: six trees between the start and a goal 20 m ahead, two of them on the
# straight line. Same bubble, rate and speed as tree_approach.yaml (see there for
# the reaction-distance calculation): 1.5 m/s, s = 1.5 m, 10 Hz, 50 ms latency.
name: forest
world: ../models/worlds/forest.xml
vehicle: ../models/m100.yaml
start: {position: [0, 0, 2]}
mission:
  waypoints: [[20, 0, 2]]
  cruise_speed_mps: 1.5
  max_accel_mps2: 1.5
  goal_tolerance_m: 0.3
duration_s: 45
seed: 17
saa:
  enabled: true
  perception_hz: 10
  latency_s: 0.05
# The first tree on the line (tree0) is placed where the world has it, 5 m along
# and 0.4 m to the left; each run moves it up to 0.3 m along and 0.2 m across, and
# draws the cruise speed (`vary:`).
encounter: {kind: place, object: tree0, along_m: 5, cross_m: 0.4}
vary:
  - {key: mission.cruise_speed_mps, range: [1.4, 1.6]}
  - {key: encounter.along_m, range: [4.7, 5.3]}
  - {key: encounter.cross_m, range: [0.2, 0.6]}
pass: {no_collision: true, reach_goal: true}
