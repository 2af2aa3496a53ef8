#include "sim/world/events.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "sim/base/errors.h"

namespace saa::sim {

std::vector<BoundEvent> BindEvents(const mjModel* m, const std::vector<Event>& events,
                                   const std::string& where) {
  std::vector<BoundEvent> out;
  for (size_t i = 0; i < events.size(); ++i) {
    BoundEvent b;
    b.event = events[i];
    const std::string key = where + ": key 'events." + std::to_string(i) + "'";
    b.body_id = mj_name2id(m, mjOBJ_BODY, b.event.body.c_str());
    if (b.body_id <= 0) throw InputError(key + ": no body named '" + b.event.body + "' in the world");
    const int j = m->body_jntadr[b.body_id];
    if (m->body_jntnum[b.body_id] == 1 && m->jnt_type[j] == mjJNT_FREE) {
      b.qpos_adr = m->jnt_qposadr[j];
      b.qvel_adr = m->jnt_dofadr[j];
    }
    b.mocap_id = m->body_mocapid[b.body_id];
    b.weight_n = m->body_subtreemass[b.body_id] * -m->opt.gravity[2];
    if (b.event.kind == Event::Kind::kLaunch && b.qvel_adr < 0) {
      throw InputError(key + ": body '" + b.event.body + "' needs a free joint to be launched");
    }
    if (b.qpos_adr < 0 && b.mocap_id < 0) {
      throw InputError(key + ": body '" + b.event.body + "' is neither free nor mocap, so it cannot move");
    }
    out.push_back(b);
  }
  return out;
}

void EndLift(mjData* d, const BoundEvent& b) { d->xfrc_applied[6 * b.body_id + 2] = 0; }

void ApplyEvent(mjData* d, const BoundEvent& b) {
  const Event& e = b.event;
  if (e.kind == Event::Kind::kLaunch && e.lift_s > 0) d->xfrc_applied[6 * b.body_id + 2] = b.weight_n;
  if (b.qpos_adr >= 0) {
    double* q = d->qpos + b.qpos_adr;
    if (e.p_W) {
      for (int i = 0; i < 3; ++i) q[i] = (*e.p_W)(i);
    }
    if (e.yaw) {
      q[3] = std::cos(*e.yaw / 2);
      q[4] = q[5] = 0;
      q[6] = std::sin(*e.yaw / 2);
    }
    double* v = d->qvel + b.qvel_adr;
    // Free-joint angular velocity is in the body frame.
    const Eigen::Quaterniond q_WB(q[3], q[4], q[5], q[6]);
    const Eigen::Vector3d w_B = q_WB.conjugate() * e.w_W;
    for (int i = 0; i < 3; ++i) {
      v[i] = e.kind == Event::Kind::kLaunch ? e.v_W(i) : 0.0;
      v[3 + i] = e.kind == Event::Kind::kLaunch ? w_B(i) : 0.0;
    }
  } else {
    if (e.p_W) {
      for (int i = 0; i < 3; ++i) d->mocap_pos[3 * b.mocap_id + i] = (*e.p_W)(i);
    }
    if (e.yaw) {
      d->mocap_quat[4 * b.mocap_id + 0] = std::cos(*e.yaw / 2);
      d->mocap_quat[4 * b.mocap_id + 1] = 0;
      d->mocap_quat[4 * b.mocap_id + 2] = 0;
      d->mocap_quat[4 * b.mocap_id + 3] = std::sin(*e.yaw / 2);
    }
  }
}

EventTimeline::EventTimeline(std::vector<BoundEvent> events) : events_(std::move(events)) {
  std::stable_sort(events_.begin(), events_.end(), [](const auto& a, const auto& b) { return a.event.t < b.event.t; });
}

void EventTimeline::Advance(const mjModel* m, mjData* d, double t, double dt) {
  while (next_ < events_.size() && events_[next_].event.t <= t + 0.5 * dt) {
    const BoundEvent& e = events_[next_++];
    ApplyEvent(d, e);
    if (e.event.kind == Event::Kind::kLaunch && e.event.lift_s > 0) lifts_.emplace_back(t + e.event.lift_s, &e);
    mj_forward(m, d);
  }
  for (auto it = lifts_.begin(); it != lifts_.end();) {
    if (it->first <= t + 0.5 * dt) {
      EndLift(d, *it->second);
      it = lifts_.erase(it);
    } else {
      ++it;
    }
  }
}

}  // namespace saa::sim
