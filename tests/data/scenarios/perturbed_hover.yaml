# Hover in a gusty wind with an erroneous state estimate: every perturb: key in use.
# The metric registry's source of metrics.json `perturb`, and the base of
# tests/sim/world/perturbation_test.cc.
name: perturbed_hover
world: ../../../models/worlds/empty.xml
vehicle: ../../../models/m100.yaml
start: {position: [0, 0, 2]}
mission: {waypoints: [[0, 0, 2]], goal_tolerance_m: 0.3}
duration_s: 6
seed: 4
perturb:
  wind: {speed_mps: [3, 5], toward_deg: {choices: [0, 90]}, vertical_mps: 0, gust_sigma_xy_mps: 0.5,
         gust_sigma_z_mps: 0.2, gust_tau_s: 1, density_kgpm3: 1.204}
  state_noise: {pos_sigma_x_m: 0.02, pos_sigma_y_m: 0.02, pos_sigma_z_m: 0.04, vel_sigma_x_mps: 0.05,
                vel_sigma_y_mps: 0.05, vel_sigma_z_mps: 0.05, pos_bias_x_m: [-0.1, 0.1], pos_bias_y_m: 0,
                pos_bias_z_m: 0, vel_bias_x_mps: 0, vel_bias_y_mps: 0, vel_bias_z_mps: 0, tau_s: 0.5}
pass: {no_collision: true, reach_goal: true}
