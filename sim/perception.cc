#include "sim/perception.h"

#include <chrono>
#include <cmath>
#include <set>

#include "core/grid/occupancy_grid.h"
#include "core/stereo/reproject.h"
#include "sim/errors.h"
#include "sim/noise.h"

namespace saa::sim {
namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<geometry::StereoRig> Rigs(const std::vector<RigBinding>& b) {
  std::vector<geometry::StereoRig> r;
  for (const auto& x : b) r.push_back(x.rig);
  return r;
}

// The highest upward-facing plane geom is the ground the drone knows about.
double GroundHeight(const mjModel* m) {
  double z = -INFINITY;
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_type[g] == mjGEOM_PLANE && d->geom_xmat[9 * g + 8] > 0.999) z = std::max(z, d->geom_xpos[3 * g + 2]);
  }
  mj_deleteData(d);
  return z;
}

// Occupied ROI cells of points (already in the decision's G), count threshold only.
std::vector<int> OccupiedCells(const std::vector<Eigen::Vector3d>& pts, double ground_z_G, const grid::GridParams& p) {
  return grid::BuildOccupancyGrid(pts, ground_z_G, p).roi_occupied;
}

// ROI cells within one cell (Chebyshev distance 1) of any of `cells`, as a mask
// over the ROI's linear indices.
std::vector<char> WithinOneOf(const std::vector<int>& cells, const grid::GridLayout& L) {
  std::vector<char> mask(L.roi_cells(), 0);
  for (int c : cells) {
    const Eigen::Vector3i ijk = L.RoiIjk(c);
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3i q = ijk + Eigen::Vector3i(dx, dy, dz);
          if ((q.array() >= 0).all() && (q.array() < L.roi_dims.array()).all()) mask[L.RoiIndex(q)] = 1;
        }
      }
    }
  }
  return mask;
}

// How many of `cells` have a cell of `other` within one cell.
int MatchedWithinOne(const std::vector<int>& cells, const std::vector<int>& other, const grid::GridLayout& L) {
  const std::vector<char> near = WithinOneOf(other, L);
  int n = 0;
  for (int c : cells) n += near[c];
  return n;
}

}  // namespace

Perception::Perception(const mjModel* m, int vehicle_body_id, const Scenario& scenario)
    : m_(m),
      sc_(scenario),
      renderer_(m),
      rigs_(DiscoverRigs(m, vehicle_body_id, renderer_.width(), renderer_.height())),
      pipeline_(Rigs(rigs_), scenario.saa.params),
      rng_(scenario.seed ^ 0x5AA5EEDULL),
      stale_(mj_makeData(m), mj_deleteData) {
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

std::vector<StereoImages> Perception::RenderPairs(mjData* d, bool want_depth, std::vector<cv::Mat1f>* depths,
                                                  std::vector<cv::Mat1b>* right_now) {
  std::vector<StereoImages> pairs(rigs_.size());
  renderer_.UpdateScene(d);
  const bool desync = sc_.noise.right_offset_steps > 0 && !history_.empty();
  for (size_t i = 0; i < rigs_.size(); ++i) {
    RenderedView l = renderer_.RenderCamera(rigs_[i].cam_l, false, want_depth);
    pairs[i].left = l.gray;
    if (want_depth) depths->push_back(l.depth_m);
    if (!desync || right_now) {
      cv::Mat1b r = renderer_.RenderCamera(rigs_[i].cam_r, false, false).gray;
      if (desync) {
        right_now->push_back(r);
      } else {
        pairs[i].right = r;
      }
    }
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
    for (size_t i = 0; i < rigs_.size(); ++i) pairs[i].right = renderer_.RenderCamera(rigs_[i].cam_r, false, false).gray;
  }
  return pairs;
}

PerceptionFrame Perception::Process(mjData* d, const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& p_WB,
                                    const Eigen::Vector3d& waypoint_W, bool keep_images) {
  PerceptionFrame f;
  f.t = d->time;
  const NoiseParams& nz = sc_.noise;
  if (nz.drop_prob > 0 && std::uniform_real_distribution<double>(0, 1)(rng_) < nz.drop_prob) {
    f.dropped = true;
    pipeline_.SkipFrame();
    return f;
  }
  const bool score = sc_.metrics.score_perception;
  const bool shadow = nz.any();
  auto t0 = std::chrono::steady_clock::now();
  std::vector<cv::Mat1f> depths;
  std::vector<cv::Mat1b> right_now;
  std::vector<StereoImages> pairs = RenderPairs(d, score, &depths, shadow ? &right_now : nullptr);
  f.render_ms = MsSince(t0);

  std::vector<StereoImages> clean;
  if (shadow) {
    clean = pairs;
    for (size_t i = 0; i < pairs.size(); ++i) {
      clean[i].left = pairs[i].left.clone();
      if (!right_now.empty()) clean[i].right = right_now[i];
      else clean[i].right = pairs[i].right.clone();
      AddImageNoise(pairs[i].left, nz.image_sigma, rng_);
      AddImageNoise(pairs[i].right, nz.image_sigma, rng_);
    }
  }

  FrameInput in;
  in.pairs = pairs;
  in.R_WB = PerturbAttitude(R_WB, nz.attitude_sigma_deg, rng_);
  in.p_WB = p_WB;
  in.waypoint_W = waypoint_W;
  in.altitude_m = std::isfinite(ground_z_) ? p_WB.z() - ground_z_ : 1e6;
  StageTimes times;
  std::vector<cv::Mat1f> disp = pipeline_.Match(pairs, &times);
  std::vector<cv::Mat1f> truth;
  if (score) {
    for (size_t i = 0; i < rigs_.size(); ++i) {
      truth.push_back(stereo::DisparityFromDepth(depths[i], rigs_[i].rig.camera.f_px, rigs_[i].rig.baseline_m));
      f.stereo_scores.push_back(stereo::ScoreDisparity(disp[i], truth[i]));
    }
  }
  for (auto& di : disp) f.blobs += AddDisparityBlobs(di, nz, rng_);
  f.decision = pipeline_.Decide(disp, in, times);
  const Decision& dec = f.decision;
  const grid::GridLayout& L = dec.grid.grid.layout;
  const double ground_z_G = -in.altitude_m;

  // Points of another attitude, re-expressed in this decision's G.
  const Eigen::Isometry3d X_GW = dec.X_WG.inverse();
  auto in_decision_G = [&](const std::vector<cv::Mat1f>& ds, const Eigen::Matrix3d& R) {
    std::vector<Eigen::Vector3d> pts = pipeline_.PointsInGrid(ds, R);
    const Eigen::Matrix3d R_GdG = X_GW.linear() * Pipeline::GridFrame(R, p_WB).linear();
    for (auto& p : pts) p = R_GdG * p;
    return pts;
  };

  std::vector<int> probable_cells;
  for (size_t i = 0; i < dec.grid.cc.kept.size(); ++i) {
    if (dec.temporal.probable[i]) probable_cells.push_back(dec.grid.cc.kept[i]);
  }
  if (score) {
    const std::vector<int> truth_cells = OccupiedCells(in_decision_G(truth, R_WB), ground_z_G, sc_.saa.params.grid);
    f.probable_cells = static_cast<int>(probable_cells.size());
    f.truth_cells = static_cast<int>(truth_cells.size());
    f.probable_matched = MatchedWithinOne(probable_cells, truth_cells, L);
    f.truth_matched = MatchedWithinOne(truth_cells, probable_cells, L);
  }
  if (shadow) {
    StageTimes ignored;
    const std::vector<cv::Mat1f> clean_disp = pipeline_.Match(clean, &ignored);
    const std::vector<int> clean_cells = OccupiedCells(in_decision_G(clean_disp, R_WB), ground_z_G, sc_.saa.params.grid);
    // Within one cell, as the OG scores: a real object's edge cell whose count
    // crosses the threshold in one pass and not the other is not noise.
    const std::set<int> probable_set(probable_cells.begin(), probable_cells.end());
    const std::vector<char> near_clean = WithinOneOf(clean_cells, L);
    for (int c : dec.grid.grid.roi_occupied) {
      if (near_clean[c]) continue;
      ++f.noise_cells;
      f.noise_rejected += probable_set.count(c) == 0;
    }
  }
  if (keep_images) {
    for (const auto& p : pairs) f.lefts.push_back(p.left);
    f.disparities = disp;
    f.truth_disparities = truth;
  }
  return f;
}

}  // namespace saa::sim
