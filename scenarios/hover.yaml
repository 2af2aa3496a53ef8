# Hover: catch a drift of 0.6 m/s and hold a point 2 m above the ground for 10 s.
name: hover
world: ../models/worlds/empty.xml
vehicle: ../models/m100.yaml
start: {position: [0, 0, 2], yaw_deg: 0, velocity: [0.5, -0.3, 0.2]}  # drifting, as after a hand launch
mission:
  waypoints: [[0, 0, 2]]
  goal_tolerance_m: 0.1
duration_s: 10
seed: 1
pass: {no_collision: true, reach_goal: true, max_pos_rmse_m: 0.05}
