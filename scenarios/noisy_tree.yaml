# Noisy tree (seed 000, Example 1's frame 340): tree_approach with the paper's
# error sources switched on: sensor noise, stereo desynchronisation (the right
# cameras expose 2 ms late), spurious matcher blobs, lost frames and attitude
# error. The filters must reject the noise cells while the tree stays probable.
#
# Measured (see the issue notes): 10 ms of desynchronisation while the drone banks
# turns the ground and the tree into persistent phantom cells that no filter here
# rejects (they repeat frame to frame), and the drone never reaches the goal; 2 ms
# is survivable. The faithful max-based sigma (eq. 5) is inflated by single far
# blobs, so this scenario uses the quantile variant (use_quantile), which reaches
# the goal where the faithful filter does not.
name: noisy_tree
world: ../models/worlds/tree.xml
vehicle: ../models/m100.yaml
start: {position: [0, 0, 2]}
mission:
  waypoints: [[10, 0, 2]]
  cruise_speed_mps: 1.5
  max_accel_mps2: 1.5
  goal_tolerance_m: 0.3
duration_s: 20
seed: 19
saa:
  enabled: true
  perception_hz: 10
  latency_s: 0.05
  temporal: {use_quantile: true, quantile: 0.9}
noise:
  image_sigma: 3.0          # gray levels, a little above a good CMOS sensor
  right_offset_steps: 2     # 2 ms at 1 kHz physics
  blobs_per_frame: 1.5      # per pair: spurious disparity disks 1-4.5 m away
  blob_radius_px: 6
  drop_prob: 0.05           # one frame in twenty is lost
  attitude_sigma_deg: 0.5   # roll/pitch error of the attitude estimate
pass: {no_collision: true, reach_goal: true}
