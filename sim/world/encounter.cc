#include "sim/world/encounter.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <stdexcept>

#include "core/guidance/mission.h"
#include "sim/base/errors.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace saa::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

[[noreturn]] void FailAt(const std::string& where, const std::string& what) { throw InputError(where + ": " + what); }

bool ParseNumber(const std::string& s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && !s.empty() && std::isfinite(*v);
}

// The values of one draw (or one corner): numbers by key, and the object.
struct Values {
  std::map<std::string, double> num;
  std::string object;
  bool has(const std::string& k) const { return num.count(k) > 0; }
  double at(const std::string& k) const { return num.at(k); }
};

std::string Format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// The fixed values of spec (every parameter drawn already).
Values FixedValues(const EncounterSpec& spec) {
  Values v;
  for (const auto& [k, p] : spec.params) {
    if (k == "object") {
      v.object = p.text;
    } else if (p.value) {
      v.num[k] = *p.value;
    }
  }
  return v;
}

// --- the nominal mission ---------------------------------------------------------

guidance::MissionGuidance Nominal(const Scenario& sc) {
  return guidance::MissionGuidance(sc.start.p_W, sc.start.yaw, sc.mission.waypoints, sc.mission.limits,
                                   sc.saa.evasive_bandwidth_radps);
}

// The body's bounding radius about its origin: geoms of its subtree [m].
double BoundingRadius(const mjModel* m, int body) {
  double r = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    int b = m->geom_bodyid[g];
    Eigen::Vector3d offset(m->geom_pos + 3 * g);
    while (b > 0 && b != body) {
      offset += Eigen::Vector3d(m->body_pos + 3 * b);
      b = m->body_parentid[b];
    }
    if (b == body) r = std::max(r, offset.norm() + m->geom_rbound[g]);
  }
  return r;
}

int FindBody(const mjModel* m, const EncounterSpec& spec, const std::string& name) {
  const int id = mj_name2id(m, mjOBJ_BODY, name.c_str());
  if (id <= 0) FailAt(spec.params.at("object").where, "no body named '" + name + "' in the world");
  return id;
}

bool IsFree(const mjModel* m, int body) {
  return m->body_jntnum[body] == 1 && m->jnt_type[m->body_jntadr[body]] == mjJNT_FREE;
}

// --- throw -------------------------------------------------------------------------

struct ThrowSolution {
  int body = -1;
  double t_cpa = 0, t_launch = 0, lift_s = 0;
  Eigen::Vector3d p_launch_W, v_obj_W, p_obj_cpa_W, p_drone_cpa_W, v_drone_cpa_W, v_rel_W;
  double yaw_cpa = 0;
};

ThrowSolution SolveThrow(const Scenario& sc, const mjModel* m, const Values& v) {
  const EncounterSpec& spec = sc.encounter;
  auto where = [&spec](const char* k) {
    const auto it = spec.params.find(k);
    return it != spec.params.end() ? it->second.where : spec.where + "." + k;
  };
  ThrowSolution s;
  s.body = FindBody(m, spec, v.object);
  if (!IsFree(m, s.body)) {
    FailAt(where("object"), "body '" + v.object + "' is not free (it needs a <freejoint/> to be thrown)");
  }
  const double speed = v.at("speed_mps"), miss = v.at("miss_m"), range = v.at("range_m");
  s.t_cpa = v.at("t_cpa_s");
  if (s.t_cpa > sc.duration_s) {
    FailAt(where("t_cpa_s"),
           "the CPA at t=" + Format(s.t_cpa) + " s is after the run ends (duration_s " + Format(sc.duration_s) + ")");
  }
  if (range <= miss) {
    FailAt(where("range_m"),
           "the launch range " + Format(range) + " m must exceed the miss distance " + Format(miss) + " m");
  }
  const control::FlatReference ref = Nominal(sc).Sample(s.t_cpa);
  s.p_drone_cpa_W = ref.p_W;
  s.v_drone_cpa_W = ref.v_W;
  s.yaw_cpa = ref.yaw;
  const double b = v.at("bearing_deg") * kDeg, e = v.at("elevation_deg") * kDeg, phi = v.at("miss_dir_deg") * kDeg;
  const Eigen::Matrix3d R_WH = Eigen::AngleAxisd(ref.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d u_W = R_WH * Eigen::Vector3d(std::cos(e) * std::cos(b), std::cos(e) * std::sin(b), std::sin(e));
  s.v_rel_W = -speed * u_W;
  s.v_obj_W = s.v_rel_W + ref.v_W;
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitZ().cross(u_W);
  if (e1.norm() < 1e-9) e1 = R_WH.col(1);  // straight from above or below: the heading frame's left
  e1.normalize();
  const Eigen::Vector3d e2 = u_W.cross(e1);
  s.p_obj_cpa_W = ref.p_W + miss * (std::cos(phi) * e1 + std::sin(phi) * e2);
  const double flight = std::sqrt(range * range - miss * miss) / speed;
  s.t_launch = s.t_cpa - flight;
  if (s.t_launch < 0) {
    FailAt(where("range_m"), "cannot reach the CPA in time: from " + Format(range) + " m at " + Format(speed) +
                                 " m/s the launch would be at t=" + Format(s.t_launch) +
                                 " s, before the run starts (shorten range_m, raise speed_mps or delay t_cpa_s)");
  }
  s.p_launch_W = s.p_obj_cpa_W - s.v_obj_W * flight;
  s.lift_s = v.has("lift_s") ? v.at("lift_s") : flight + 1.0;
  if (s.lift_s < flight) {
    FailAt(where("lift_s"), "the lift of " + Format(s.lift_s) + " s ends before the CPA (" + Format(flight) +
                                " s after the launch): the object would fall short");
  }
  const double r_obj = BoundingRadius(m, s.body);
  if (s.p_launch_W.z() - r_obj < 0) {
    FailAt(where("elevation_deg"), "the launch point (" + Format(s.p_launch_W.x()) + ", " + Format(s.p_launch_W.y()) +
                                       ", " + Format(s.p_launch_W.z()) + ") m is below the ground (z = 0)");
  }
  if (s.p_obj_cpa_W.z() - r_obj < 0) FailAt(where("miss_m"), "the object would pass under the ground at the CPA");
  return s;
}

// --- place -------------------------------------------------------------------------

struct PlaceSolution {
  int body = -1;
  Eigen::Vector3d p_path_W, p_W;
  double path_heading = 0, yaw = 0, scale = 1, path_length_m = 0;
};

PlaceSolution SolvePlace(const Scenario& sc, const mjModel* m, const Values& v) {
  const EncounterSpec& spec = sc.encounter;
  PlaceSolution s;
  s.body = FindBody(m, spec, v.object);
  const std::string& obj_where = spec.params.at("object").where;
  if (m->body_parentid[s.body] != 0) FailAt(obj_where, "body '" + v.object + "' must be a child of the worldbody");
  if (m->body_jntnum[s.body] != 0 && !IsFree(m, s.body)) {
    FailAt(obj_where, "body '" + v.object + "' has joints other than one free joint, so it cannot be placed");
  }
  s.scale = v.at("scale");
  for (int g = 0; g < m->ngeom; ++g) {
    int b = m->geom_bodyid[g];
    while (b > 0 && b != s.body) b = m->body_parentid[b];
    if (b != s.body || s.scale == 1) continue;
    const int t = m->geom_type[g];
    if (t == mjGEOM_MESH || t == mjGEOM_HFIELD || t == mjGEOM_PLANE) {
      const auto it = spec.params.find("scale");
      FailAt(it != spec.params.end() ? it->second.where : spec.where, "body '" + v.object +
                                                                          "' has a mesh, height field or plane geom; "
                                                                          "only primitive geoms can be scaled");
    }
  }
  // The nominal path as arc length over time, sampled at 100 Hz over the run.
  guidance::MissionGuidance g = Nominal(sc);  // Sample is the loop's, not const
  std::vector<Eigen::Vector3d> pts;
  std::vector<double> arc;
  for (double t = 0; t <= sc.duration_s + 1e-9; t += 0.01) {
    const Eigen::Vector3d p = g.Sample(t).p_W;
    arc.push_back(pts.empty() ? 0.0 : arc.back() + (p - pts.back()).norm());
    pts.push_back(p);
  }
  s.path_length_m = arc.back();
  const double along = v.at("along_m");
  if (along > s.path_length_m) {
    FailAt(spec.params.at("along_m").where, "along_m " + Format(along) + " m is beyond the nominal path (" +
                                                Format(s.path_length_m) + " m long within duration_s)");
  }
  auto at = [&](double a) {
    a = std::clamp(a, 0.0, s.path_length_m);
    const size_t i = std::min<size_t>(std::upper_bound(arc.begin(), arc.end(), a) - arc.begin(), arc.size() - 1);
    if (i == 0) return pts[0];
    const double seg = arc[i] - arc[i - 1];
    return seg > 0 ? Eigen::Vector3d(pts[i - 1] + (a - arc[i - 1]) / seg * (pts[i] - pts[i - 1])) : pts[i];
  };
  s.p_path_W = at(along);
  Eigen::Vector3d tangent = at(along + 0.05) - at(along - 0.05);
  tangent.z() = 0;
  s.path_heading = tangent.norm() > 1e-6 ? std::atan2(tangent.y(), tangent.x()) : sc.start.yaw;
  const Eigen::Vector3d left(-std::sin(s.path_heading), std::cos(s.path_heading), 0);
  s.p_W = s.p_path_W + v.at("cross_m") * left;
  const int jnt = m->body_jntadr[s.body];
  s.p_W.z() = IsFree(m, s.body) ? m->qpos0[m->jnt_qposadr[jnt] + 2] : m->body_pos[3 * s.body + 2];  // its own height
  s.yaw = s.path_heading + v.at("yaw_deg") * kDeg;
  return s;
}

std::vector<double> Vec(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

// Every corner of spec's draws: each range end and each choice, all combinations.
std::vector<Values> Corners(const EncounterSpec& spec) {
  std::vector<Values> out = {FixedValues(spec)};
  for (const auto& [k, p] : spec.params) {
    if (!p.drawn()) continue;
    std::vector<std::string> options;
    if (p.range) {
      options = {Format(p.range->first), Format(p.range->second)};
    } else {
      options = p.choices;
    }
    std::vector<Values> next;
    for (const Values& base : out) {
      for (const auto& o : options) {
        Values v = base;
        double x = 0;
        if (k == "object") {
          v.object = o;
        } else if (ParseNumber(o, &x)) {
          v.num[k] = x;
        }
        next.push_back(v);
      }
    }
    out.swap(next);
  }
  return out;
}

std::string Describe(const Values& v) {
  std::string s = "object=" + v.object;
  for (const auto& [k, x] : v.num) s += ", " + k + "=" + Format(x);
  return s;
}

// Scales body's descendants' offsets and its subtree's geoms by scale.
void ScaleSubtree(mjModel* m, int body, double scale) {
  for (int b = 0; b < m->nbody; ++b) {  // descendants' offsets
    int a = m->body_parentid[b];
    while (a > 0 && a != body) a = m->body_parentid[a];
    if (b != body && a == body) {
      for (int i = 0; i < 3; ++i) m->body_pos[3 * b + i] *= scale;
    }
  }
  for (int g = 0; g < m->ngeom; ++g) {
    int a = m->geom_bodyid[g];
    while (a > 0 && a != body) a = m->body_parentid[a];
    if (a != body) continue;
    for (int i = 0; i < 3; ++i) {
      m->geom_size[3 * g + i] *= scale;
      m->geom_pos[3 * g + i] *= scale;
    }
    m->geom_rbound[g] *= scale;
    m->geom_sameframe[g] = 0;  // its offset is no longer the body's or the inertial frame's
  }
}

// The throw for v: its launch event, and the launch and the closest approach recorded
// in rec.
Event ApplyThrow(const mjModel* m, const Values& v, const Scenario& sc, nlohmann::json& rec) {
  const ThrowSolution s = SolveThrow(sc, m, v);
  Event e;
  e.kind = Event::Kind::kLaunch;
  e.t = s.t_launch;
  e.body = v.object;
  e.p_W = s.p_launch_W;
  e.v_W = s.v_obj_W;
  e.lift_s = s.lift_s;
  rec["launch"] = {{"t_s", s.t_launch},
                   {"position", Vec(s.p_launch_W)},
                   {"velocity", Vec(s.v_obj_W)},
                   {"lift_s", s.lift_s},
                   {"event", sc.events.size()}};  // after the scenario's own
  rec["cpa"] = {{"t_s", s.t_cpa},
                {"drone_position", Vec(s.p_drone_cpa_W)},
                {"drone_velocity", Vec(s.v_drone_cpa_W)},
                {"drone_yaw_deg", s.yaw_cpa / kDeg},
                {"object_position", Vec(s.p_obj_cpa_W)},
                {"relative_velocity", Vec(s.v_rel_W)}};
  return e;
}

// Moves and turns the placed body in the model (its free joint's qpos0, else its
// body pose), and scales it with its subtree.
void Place(mjModel* m, const PlaceSolution& s) {
  const Eigen::Quaterniond q_yaw(Eigen::AngleAxisd(s.yaw, Eigen::Vector3d::UnitZ()));
  auto turn = [&q_yaw](mjtNum* q) {  // q <- q_yaw * q, MuJoCo's (w, x, y, z)
    const Eigen::Quaterniond r = q_yaw * Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    q[0] = r.w(), q[1] = r.x(), q[2] = r.y(), q[3] = r.z();
  };
  if (IsFree(m, s.body)) {
    mjtNum* q = m->qpos0 + m->jnt_qposadr[m->body_jntadr[s.body]];
    for (int i = 0; i < 3; ++i) q[i] = s.p_W(i);
    turn(q + 3);
  } else {
    for (int i = 0; i < 3; ++i) m->body_pos[3 * s.body + i] = s.p_W(i);
    turn(m->body_quat + 4 * s.body);
  }
  if (s.scale != 1) ScaleSubtree(m, s.body, s.scale);
}

}  // namespace

void CheckEncounter(const Scenario& sc) {
  if (!sc.encounter.enabled()) return;
  if (sc.explore.enabled)
    FailAt(sc.encounter.where, "an encounter needs the mission's waypoints; exploration plans its own");
  const ModelPtr model = LoadComposedModel(sc.world_path, sc.vehicle.model_path);
  for (const Values& v : Corners(sc.encounter)) {
    try {
      if (sc.encounter.kind == EncounterSpec::Kind::kThrow) {
        (void)SolveThrow(sc, model.get(), v);
      } else {
        (void)SolvePlace(sc, model.get(), v);
      }
    } catch (const InputError& e) {
      throw InputError(std::string(e.what()) + " (at the corner " + Describe(v) + " of the drawn ranges)");
    }
  }
}

AppliedEncounter ApplyEncounter(mjModel* m, const Scenario& sc) {
  const EncounterSpec& spec = sc.encounter;
  AppliedEncounter out;
  if (!spec.enabled()) return out;
  if (sc.explore.enabled) FailAt(spec.where, "an encounter needs the mission's waypoints; exploration plans its own");
  for (const auto& [k, p] : spec.params) {
    if (p.drawn()) throw std::logic_error("ApplyEncounter: encounter." + k + " is still drawn: Resolve the scenario first");
  }
  const Values v = FixedValues(spec);
  nlohmann::json drawn = nlohmann::json::object();
  drawn["object"] = v.object;
  for (const auto& [k, x] : v.num) drawn[k] = x;
  out.record = {{"kind", spec.kind == EncounterSpec::Kind::kThrow ? "throw" : "place"}, {"drawn", drawn}};
  if (spec.kind == EncounterSpec::Kind::kThrow) {
    out.launch = ApplyThrow(m, v, sc, out.record);
  } else {
    const PlaceSolution s = SolvePlace(sc, m, v);
    Place(m, s);
    out.record["placement"] = {{"position", Vec(s.p_W)},
                               {"yaw_deg", s.yaw / kDeg},
                               {"scale", s.scale},
                               {"path_point", Vec(s.p_path_W)},
                               {"path_heading_deg", s.path_heading / kDeg},
                               {"path_length_m", s.path_length_m}};
  }
  return out;
}

}  // namespace saa::sim
