# Recovery from 150 deg of roll at 10 m (Lee et al. 2010's upside-down example,
# here with non-negative rotor thrust): hold the start point.
name: flip
world: ../../../models/worlds/empty.xml
vehicle: ../../../models/m100.yaml
start: {position: [0, 0, 10], roll_deg: 150}
mission:
  waypoints: [[0, 0, 10]]
  goal_tolerance_m: 0.5
duration_s: 5
seed: 1
