#include "sim/scenario.h"

#include <cmath>
#include <filesystem>

#include "sim/yaml_reader.h"

namespace saa::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

}  // namespace

VehicleConfig LoadVehicleConfig(const std::string& path) {
  const std::set<std::string> none;
  YamlMap m(LoadYamlFile(path), path, "", &none);
  VehicleConfig v;
  v.config_path = path;
  v.model_path = m.GetExistingPath("model");
  v.body = m.RequireString("body");
  const auto rotors = m.GetStrings("rotors");
  if (rotors.size() != 4) m.Fail("rotors", "expected the names of exactly 4 thrust actuators");
  std::copy(rotors.begin(), rotors.end(), v.rotors.begin());
  v.motor_tau_s = m.GetPositive("motor_tau_s", v.motor_tau_s);
  if (m.Has("thrust_max_n")) v.thrust_max_n = m.GetPositive("thrust_max_n", 1);
  if (m.Has("yaw_coeff_m")) v.yaw_coeff_m = m.GetDouble("yaw_coeff_m", 0);
  m.Finish();
  return v;
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = LoadYamlFile(path);
  std::set<std::string> overridden;
  for (const auto& o : overrides) ApplyOverride(root, o, &overridden);

  Scenario s;
  s.path = path;
  s.overrides = overrides;
  YamlMap top(root, path, "", &overridden);
  s.name = top.RequireString("name");
  s.world_path = top.GetExistingPath("world");
  {
    const std::string vpath = top.GetExistingPath("vehicle");
    s.vehicle = LoadVehicleConfig(vpath);
  }
  s.duration_s = top.GetPositive("duration_s", s.duration_s);
  s.seed = top.GetUInt("seed", s.seed);
  s.world_radius_m = top.GetPositive("world_radius_m", s.world_radius_m);

  YamlMap start = top.Sub("start");
  s.start.p_W = start.GetVec3("position", s.start.p_W);
  s.start.yaw = start.GetDouble("yaw_deg", 0) * kDeg;
  s.start.roll = start.GetDouble("roll_deg", 0) * kDeg;
  s.start.pitch = start.GetDouble("pitch_deg", 0) * kDeg;
  s.start.v_W = start.GetVec3("velocity", s.start.v_W);
  start.Finish();

  YamlMap mission = top.Sub("mission");
  for (const auto& row : mission.GetRows("waypoints")) {
    if (row.size() != 3 && row.size() != 4) {
      mission.Fail("waypoints", "each waypoint is [x, y, z] or [x, y, z, yaw_deg]");
    }
    guidance::Waypoint w;
    w.p_W = Eigen::Vector3d(row[0], row[1], row[2]);
    w.yaw = row.size() == 4 ? row[3] * kDeg : std::nan("");
    s.mission.waypoints.push_back(w);
  }
  if (s.mission.waypoints.empty()) {
    // No mission: hold the start pose.
    s.mission.waypoints.push_back({s.start.p_W, s.start.yaw});
  }
  // A waypoint without a yaw keeps the heading it inherits.
  double yaw = s.start.yaw;
  for (auto& w : s.mission.waypoints) {
    if (std::isnan(w.yaw)) w.yaw = yaw;
    yaw = w.yaw;
  }
  s.mission.limits.cruise_speed_mps =
      mission.GetPositive("cruise_speed_mps", s.mission.limits.cruise_speed_mps);
  s.mission.limits.max_accel_mps2 =
      mission.GetPositive("max_accel_mps2", s.mission.limits.max_accel_mps2);
  s.mission.limits.max_yaw_rate =
      mission.GetPositive("max_yaw_rate_dps", s.mission.limits.max_yaw_rate / kDeg) * kDeg;
  s.mission.goal_tolerance_m = mission.GetPositive("goal_tolerance_m", s.mission.goal_tolerance_m);
  mission.Finish();

  YamlMap rates = top.Sub("rates");
  s.rates.physics_hz = rates.GetPositive("physics_hz", s.rates.physics_hz);
  s.rates.control_hz = rates.GetPositive("control_hz", s.rates.control_hz);
  s.rates.log_hz = rates.GetPositive("log_hz", s.rates.log_hz);
  for (const char* k : {"control_hz", "log_hz"}) {
    const double r = std::string(k) == "control_hz" ? s.rates.control_hz : s.rates.log_hz;
    const double ratio = s.rates.physics_hz / r;
    if (ratio < 1 || std::abs(ratio - std::round(ratio)) > 1e-9) {
      rates.Fail(k, "must divide physics_hz (" + std::to_string(s.rates.physics_hz) + ")");
    }
  }
  rates.Finish();

  YamlMap ctl = top.Sub("controller");
  auto gain = [&ctl](const std::string& key, Eigen::Vector3d* g) {
    if (!ctl.Has(key)) return;
    *g = ctl.GetVec3(key, *g);
    if ((g->array() <= 0).any()) ctl.Fail(key, "gains must be positive");
  };
  gain("kx", &s.gains.kx);
  gain("kv", &s.gains.kv);
  gain("kR", &s.gains.kR);
  gain("kW", &s.gains.kW);
  ctl.Finish();

  YamlMap pass = top.Sub("pass");
  s.pass.no_collision = pass.GetBool("no_collision", s.pass.no_collision);
  s.pass.reach_goal = pass.GetBool("reach_goal", s.pass.reach_goal);
  s.pass.allow_ground_contact = pass.GetBool("allow_ground_contact", s.pass.allow_ground_contact);
  if (pass.Has("max_pos_rmse_m")) s.pass.max_pos_rmse_m = pass.GetPositive("max_pos_rmse_m", 1);
  if (pass.Has("max_tilt_deg")) s.pass.max_tilt_deg = pass.GetPositive("max_tilt_deg", 1);
  pass.Finish();

  top.Finish();
  return s;
}

}  // namespace saa::sim
