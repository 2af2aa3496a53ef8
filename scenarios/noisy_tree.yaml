# Noisy tree (Godaliyadda et al., "A Sense and Avoid Algorithm using Surround Stereo Vision for Drones", Example 1's frame 340): tree_approach with the paper's
# error sources switched on: sensor noise, stereo desynchronisation (the right
# cameras expose 2 ms late), spurious matcher blobs, lost frames and attitude
# error. The filters must reject the noise cells while the tree stays probable.
#
# The levels are where the paper's filters still work; measured with this file
# (faithful temporal filter unless noted; noise_rejected_pct, og_recall):
#   image_sigma 2, blobs 0.3 per pair:              92 %, 0.89  (quantile sigma: 93 %, 0.93)
#   image_sigma 3, blobs 0.3:                       75 %, 0.97, goal not reached
#   image_sigma 2, blobs 0.5:                       82 %, 0.90, ground contact
#   image_sigma 3, blobs 1.5 (quantile sigma):      42 %, 0.97
#   10 ms desynchronisation while banking:          phantom ground and tree cells that
#                                                   repeat every frame; no filter here
#                                                   rejects them and the goal is lost.
# Random blobs defeat eq. 4 by density: a new blob is "probable" when it falls
# within 2.58 sigma >= 1.29 m of any object of the previous frame, blobs included.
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
noise:
  image_sigma: 2.0          # gray levels, about a good CMOS sensor in daylight
  right_offset_steps: 2     # 2 ms at 1 kHz physics
  blobs_per_frame: 0.3      # per pair: spurious disparity disks 0.6-3 m away
  blob_radius_px: 6
  drop_prob: 0.05           # one frame in twenty is lost
  attitude_sigma_deg: 0.5   # roll/pitch error of the attitude estimate
# The tree where tree_approach puts it, drawn per repeat like there, so the
# repeats are different encounters as well as different noise.
encounter: {kind: place, object: tree, along_m: 6, cross_m: 0}
vary:
  - {key: encounter.along_m, range: [5.5, 6.5]}
  - {key: encounter.cross_m, range: [-0.15, 0.15]}
pass: {no_collision: true, reach_goal: true}
