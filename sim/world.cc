#include "sim/world.h"

#include <cmath>

#include "sim/errors.h"

namespace saa::sim {

ModelPtr LoadComposedModel(const std::string& world_path, const std::string& vehicle_model_path) {
  // MuJoCo 2.2 has no model-editing API: compose at the MJCF level. The composed
  // document lives in a VFS with no directory, so absolute include paths work.
  const std::string xml = "<mujoco model=\"scenario\"><include file=\"" + world_path +
                          "\"/><include file=\"" + vehicle_model_path + "\"/></mujoco>";
  std::string error;
  ModelPtr m = CompileMjcf(xml, &error);
  if (!m) {
    throw InputError(world_path + " + " + vehicle_model_path + ": MuJoCo cannot compile the model: " + error);
  }
  return m;
}

Vehicle BindVehicle(const mjModel* m, const VehicleConfig& config) {
  Vehicle v;
  const std::string& where = config.config_path;
  v.body_id = mj_name2id(m, mjOBJ_BODY, config.body.c_str());
  if (v.body_id < 0) throw InputError(where + ": key 'body': no body named '" + config.body + "' in " + config.model_path);
  const int jnt = m->body_jntadr[v.body_id];
  if (m->body_jntnum[v.body_id] != 1 || m->jnt_type[jnt] != mjJNT_FREE || m->body_parentid[v.body_id] != 0) {
    throw InputError(where + ": key 'body': '" + config.body + "' must be a child of the world with one free joint");
  }
  v.qpos_adr = m->jnt_qposadr[jnt];
  v.qvel_adr = m->jnt_dofadr[jnt];
  v.motor_tau_s = config.motor_tau_s;

  // Mass and inertia of the whole vehicle subtree about its CoM, body frame.
  // MuJoCo stores each body's principal inertia and frame; combine them (parallel axes).
  Eigen::Vector3d c_B = Eigen::Vector3d::Zero();
  double mass = 0;
  std::vector<int> bodies;
  for (int b = 0; b < m->nbody; ++b) {
    int r = b;
    while (r != 0 && r != v.body_id) r = m->body_parentid[r];
    if (r == v.body_id) bodies.push_back(b);
  }
  // Child bodies are expressed in their parent's frame; the vehicle is normally a
  // single body, and nested bodies must be rigidly attached (weld) to be valid here.
  for (int b : bodies) {
    if (b != v.body_id && m->body_jntnum[b] != 0) {
      throw InputError(where + ": body '" + config.body + "' has jointed child bodies; a rigid quadrotor is expected");
    }
  }
  // Poses of each body relative to the vehicle body via the model's default pose.
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_WB(d->xmat + 9 * v.body_id);
  const Eigen::Vector3d p_WB(d->xpos + 3 * v.body_id);
  std::vector<Eigen::Vector3d> c_Bs;
  std::vector<Eigen::Matrix3d> I_Bs;
  for (int b : bodies) {
    Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_WI(d->ximat + 9 * b);
    const Eigen::Matrix3d R_BI = R_WB.transpose() * R_WI;
    const Eigen::Vector3d p_BI = R_WB.transpose() * (Eigen::Vector3d(d->xipos + 3 * b) - p_WB);
    const Eigen::Vector3d I_diag(m->body_inertia + 3 * b);
    c_Bs.push_back(p_BI);
    I_Bs.push_back(R_BI * I_diag.asDiagonal() * R_BI.transpose());
    mass += m->body_mass[b];
    c_B += m->body_mass[b] * p_BI;
  }
  if (!(mass > 0)) throw InputError(where + ": body '" + config.body + "' has no mass");
  c_B /= mass;
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < bodies.size(); ++i) {
    const Eigen::Vector3d r = c_Bs[i] - c_B;
    J += I_Bs[i] + m->body_mass[bodies[i]] * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  v.body.mass_kg = mass;
  v.body.J_B = J;

  for (int i = 0; i < 4; ++i) {
    const std::string& name = config.rotors[i];
    const int a = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
    const std::string key = where + ": key 'rotors': actuator '" + name + "'";
    if (a < 0) throw InputError(key + " not found in " + config.model_path);
    if (m->actuator_trntype[a] != mjTRN_SITE) throw InputError(key + " must act on a site");
    const int site = m->actuator_trnid[2 * a];
    int sb = m->site_bodyid[site];
    while (sb != 0 && sb != v.body_id) sb = m->body_parentid[sb];
    if (sb != v.body_id) throw InputError(key + " acts on a site outside body '" + config.body + "'");
    if (m->actuator_dyntype[a] != mjDYN_NONE || m->actuator_gaintype[a] != mjGAIN_FIXED ||
        m->actuator_biastype[a] != mjBIAS_NONE || m->actuator_gainprm[a * mjNGAIN] != 1) {
      throw InputError(key + " must be a plain motor (force = gear * ctrl); the rotor lag is applied by the simulator");
    }
    const mjtNum* gear = m->actuator_gear + 6 * a;
    // Thrust along the site's z axis, which must be the body's z axis.
    Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_WS(d->site_xmat + 9 * site);
    const Eigen::Vector3d z_B = R_WB.transpose() * R_WS.col(2);
    if (std::abs(gear[0]) > 1e-12 || std::abs(gear[1]) > 1e-12 || !(gear[2] > 0) ||
        std::abs(gear[3]) > 1e-12 || std::abs(gear[4]) > 1e-12 || z_B.z() < 1 - 1e-9) {
      throw InputError(key + ": expected thrust along the body's +z (gear \"0 0 g 0 0 k\" on a site aligned with the body)");
    }
    v.actuator_ids[i] = a;
    v.ctrl_per_n[i] = 1.0 / gear[2];
    control::Rotor& r = v.rotors[i];
    r.p_BR = R_WB.transpose() * (Eigen::Vector3d(d->site_xpos + 3 * site) - p_WB) - c_B;
    r.yaw_coeff_m = config.yaw_coeff_m ? *config.yaw_coeff_m : gear[5] / gear[2];
    if (config.thrust_max_n) {
      r.f_max_N = *config.thrust_max_n;
    } else if (m->actuator_ctrllimited[a]) {
      r.f_max_N = m->actuator_ctrlrange[2 * a + 1] * gear[2];
      if (m->actuator_ctrlrange[2 * a] > 0) throw InputError(key + ": ctrlrange must include 0 (rotors can stop)");
    } else {
      throw InputError(key + " has no ctrlrange; give thrust_max_n in " + where);
    }
    if (!(r.f_max_N > 0)) throw InputError(key + ": thrust limit must be positive");
  }
  mj_deleteData(d);
  if (!config.yaw_coeff_m) {
    bool any = false;
    for (const auto& r : v.rotors) any |= r.yaw_coeff_m != 0;
    if (!any) throw InputError(where + ": the rotors' gear has no yaw torque; give yaw_coeff_m");
  }
  return v;
}

}  // namespace saa::sim
