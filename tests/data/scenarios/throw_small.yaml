# A small, fast throw campaign for the report and slurm tests: the box thrown at a
# hovering drone from ahead, the left or behind (behind: out of every camera's view),
# closing at 3-5 m/s with a miss of 0.2-1.4 m, so some draws collide, some pass
# close and some miss; 3.5 s flights at 5 Hz perception keep each run about a second.
name: throw_small
world: ../../../models/worlds/throw.xml
vehicle: ../../../models/m100.yaml
start: {position: [0, 0, 2]}
mission:
  waypoints: [[0, 0, 2]]
  goal_tolerance_m: 0.3
duration_s: 3.5
seed: 7
saa:
  enabled: true
  perception_hz: 5
  latency_s: 0.05
  avoid: {bubble_radius_m: 3.0}
encounter:
  kind: throw
  object: box
  bearing_deg: {choices: [0, 90, 180]}
  speed_mps: [3, 5]
  miss_m: [0.2, 1.4]
  range_m: [4, 5]
  t_cpa_s: 2.5
pass: {no_collision: true, reach_goal: true}
