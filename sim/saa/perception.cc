#include "sim/saa/perception.h"

#include <algorithm>
#include <cmath>

#include "core/util/stopwatch.h"
#include "sim/base/errors.h"
#include "sim/saa/noise.h"
#include "sim/saa/opencv_matchers.h"

namespace saa::sim {
namespace {

// Without a ground plane the drone is told it is this high [m]: the OG drops no
// ground points and avoid setpoints have no floor (the simulation warns about it).
constexpr double kNoGroundAltitude_m = 1e6;

std::vector<geometry::StereoRig> Rigs(const std::vector<RigBinding>& b) {
  std::vector<geometry::StereoRig> r;
  for (const auto& x : b) r.push_back(x.rig);
  return r;
}

}  // namespace

double GroundHeight(const mjModel* m) {
  double z = -INFINITY;
  DataPtr d(mj_makeData(m));
  mj_forward(m, d.get());
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_type[g] == mjGEOM_PLANE && d->geom_xmat[9 * g + 8] > 0.999) z = std::max(z, d->geom_xpos[3 * g + 2]);
  }
  return z;
}

Perception::Perception(const mjModel* m, int vehicle_body_id, const Scenario& scenario)
    : m_(m),
      sc_(scenario),
      renderer_(m),
      rigs_(DiscoverRigs(m, vehicle_body_id, renderer_.width(), renderer_.height())),
      models_(Rigs(rigs_)),
      stereo_([&scenario] { return MakeMatcher(scenario.saa.matcher, scenario.saa.common.stereo); },
              scenario.saa.common.threads, std::max<int>(1, static_cast<int>(rigs_.size()))),
      rng_(scenario.seed ^ 0x5AA5EEDULL),
      stale_(mj_makeData(m)) {
  if (rigs_.empty()) {
    throw InputError(scenario.vehicle.model_path + ": the SAA needs stereo cameras named <pair>_l/<pair>_r on the vehicle");
  }
  ground_z_ = GroundHeight(m);
}

void Perception::RecordState(const mjData* d) {
  const int k = sc_.noise.right_offset_steps;
  if (k <= 0) return;
  Snapshot s;
  s.qpos.assign(d->qpos, d->qpos + m_->nq);
  s.mocap_pos.assign(d->mocap_pos, d->mocap_pos + 3 * m_->nmocap);
  s.mocap_quat.assign(d->mocap_quat, d->mocap_quat + 4 * m_->nmocap);
  history_.push_back(std::move(s));
  while (static_cast<int>(history_.size()) > k) history_.pop_front();
}

std::vector<StereoImages>& Perception::RenderPairs(mjData* d) {
  std::vector<StereoImages>& pairs = pairs_;
  pairs.resize(rigs_.size());
  renderer_.UpdateScene(d);
  const bool desync = sc_.noise.right_offset_steps > 0 && !history_.empty();
  for (size_t i = 0; i < rigs_.size(); ++i) {
    renderer_.RenderCameraGray(rigs_[i].cam_l, pairs[i].left);
    if (!desync) renderer_.RenderCameraGray(rigs_[i].cam_r, pairs[i].right);
  }
  if (desync) {
    // The right cameras' shutters lag by right_offset_steps physics steps.
    const Snapshot& s = history_.front();
    std::copy(s.qpos.begin(), s.qpos.end(), stale_->qpos);
    std::copy(s.mocap_pos.begin(), s.mocap_pos.end(), stale_->mocap_pos);
    std::copy(s.mocap_quat.begin(), s.mocap_quat.end(), stale_->mocap_quat);
    mj_kinematics(m_, stale_.get());
    mj_camlight(m_, stale_.get());
    renderer_.UpdateScene(stale_.get());
    for (size_t i = 0; i < rigs_.size(); ++i) renderer_.RenderCameraGray(rigs_[i].cam_r, pairs[i].right);
  }
  return pairs;
}

void Perception::RenderTruth(mjData* d, const std::vector<StereoImages>& pairs, bool shadow, FrameTruth* truth) {
  const bool desync = sc_.noise.right_offset_steps > 0 && !history_.empty();
  renderer_.UpdateScene(d);  // a desynchronised frame left the scene at the right cameras' time
  for (size_t i = 0; i < rigs_.size(); ++i) {
    truth->depth_m.push_back(renderer_.RenderCamera(rigs_[i].cam_l, false, true).depth_m);
    if (!shadow) continue;
    StereoImages clean;
    clean.left = pairs[i].left.clone();
    clean.right = desync ? renderer_.RenderCamera(rigs_[i].cam_r, false, false).gray : pairs[i].right.clone();
    truth->clean.push_back(clean);
  }
}

const Frame* Perception::Sense(mjData* d, const control::BodyState& s, const Eigen::Vector3d& waypoint_W,
                               const predict::RefState& flown, bool match, bool with_truth, bool keep_images,
                               PerceptionFrame* f) {
  *f = PerceptionFrame{};
  f->t = d->time;
  Frame& in = frame_;
  in.index = frames_++;
  const NoiseParams& nz = sc_.noise;
  if (nz.drop_prob > 0 && std::uniform_real_distribution<double>(0, 1)(rng_) < nz.drop_prob) {
    f->dropped = true;
    return nullptr;
  }
  const Stopwatch render;
  // The perception's own images, which the next frame renders over: what outlives
  // this frame is cloned.
  std::vector<StereoImages>& pairs = RenderPairs(d);
  f->render_ms = render.ms();
  // The noise-free shadow pass needs the clean images (and, desynchronised, the
  // right views at the true time).
  if (with_truth) RenderTruth(d, pairs, nz.any(), &f->truth);
  if (nz.any()) {
    for (auto& p : pairs) {
      AddImageNoise(p.left, nz.image_sigma, rng_);
      AddImageNoise(p.right, nz.image_sigma, rng_);
    }
  }
  in.t_s = f->t;
  in.rigs = models_;
  in.pairs = pairs;
  in.R_WB = PerturbAttitude(s.R_WB, nz.attitude_sigma_deg, rng_);
  in.p_WB = s.p_WB;
  in.v_WB_W = s.v_WB_W;
  in.altitude_m = std::isfinite(ground_z_) ? s.p_WB.z() - ground_z_ : kNoGroundAltitude_m;
  in.flown = flown;
  in.waypoint_W = waypoint_W;
  in.cruise_speed_mps = sc_.mission.limits.cruise_speed_mps;
  in.disparities = {};
  if (match || with_truth) Match(with_truth, f);
  if (with_truth) {
    f->truth.scored = true;
    f->truth.R_WB = s.R_WB;
    f->truth.p_WB = s.p_WB;
  }
  if (keep_images) {
    for (const auto& p : pairs) f->lefts.push_back(p.left.clone());
    for (const auto& di : in.disparities) f->disparities.push_back(di.clone());
  }
  return &in;
}

void Perception::Match(bool with_truth, PerceptionFrame* f) {
  // The stage's own images, which its next Match (the scorer's shadow pass included)
  // overwrites: what outlives this frame is cloned.
  std::vector<cv::Mat1f>& disp = stereo_.Match(pairs_, &f->stereo_times);
  // Blobs are painted in place: score the stereo on what the matcher made.
  if (with_truth) {
    for (const auto& di : disp) f->truth.disparities.push_back(di.clone());
  }
  for (auto& di : disp) f->blobs += AddDisparityBlobs(di, sc_.noise, rng_);
  frame_.disparities = disp;
}

}  // namespace saa::sim
