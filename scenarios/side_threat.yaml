# Side threat (Godaliyadda et al., "A Sense and Avoid Algorithm using Surround Stereo Vision for Drones", Example 3): while the drone cruises to a waypoint 10 m
# ahead, a box comes at it from the left on a collision course. A collision course
# keeps a constant bearing, here about 63 deg left of the heading: only the left
# pair (which covers 45-135 deg) ever sees it.
# Bound as in thrown_box.yaml: closing speed sqrt(1^2 + 2^2) = 2.2 m/s against
# (3.0 - 0.75) m / (0.1 + 0.05 + 0.55) s = 3.2 m/s at s = 3 m and 20 Hz.
# The box starts 6 m to the left of where the drone will be at t = 5.7 s and
# flies 6 m at 2 m/s, weight cancelled (see thrown_box.yaml).
name: side_threat
world: ../models/worlds/throw.xml
vehicle: ../models/m100.yaml
start: {position: [0, 0, 2]}
mission:
  waypoints: [[10, 0, 2]]
  cruise_speed_mps: 1.0
  max_accel_mps2: 1.5
  goal_tolerance_m: 0.3
duration_s: 22
seed: 13
saa:
  enabled: true
  perception_hz: 20
  latency_s: 0.05
  avoid: {bubble_radius_m: 3.0}
events:
  - {t_s: 2.67, launch: box, position: [5.0, 6.0, 2.0], velocity: [0, -2.0, 0], spin_dps: [30, 0, 60], lift_s: 6.0}
# Each batch repeat draws where the box crosses the path (0.3 m either way) and
# its speed, so the bearing and closing speed change a little.
vary:
  - {key: events.0.position.0, range: [4.7, 5.3]}
  - {key: events.0.velocity.1, range: [-2.1, -1.9]}
pass: {no_collision: true, reach_goal: true}
