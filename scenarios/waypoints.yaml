# A square of 5 m legs at 2 m/s cruise, climbing and descending on the way,
# with a heading change on the third leg. Each leg starts and stops at rest.
name: waypoints
world: ../models/worlds/empty.xml
vehicle: ../models/m100.yaml
start: {position: [0, 0, 2], yaw_deg: 0}
mission:
  waypoints:
    - [5, 0, 2]
    - [5, 5, 3]
    - [0, 5, 3, 90]
    - [0, 0, 2]
  cruise_speed_mps: 2.0
  max_accel_mps2: 2.0
  goal_tolerance_m: 0.2
duration_s: 24
seed: 1
pass: {no_collision: true, reach_goal: true, max_pos_rmse_m: 0.15}
