# A 5 m step in x, fed through the reference generator at 3 m/s, 4 m/s^2.
name: step
world: ../../../models/worlds/empty.xml
vehicle: ../../../models/m100.yaml
start: {position: [0, 0, 2]}
mission:
  waypoints: [[5, 0, 2]]
  cruise_speed_mps: 3.0
  max_accel_mps2: 4.0
  goal_tolerance_m: 0.05
duration_s: 6
seed: 1
