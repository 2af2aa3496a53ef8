#include "sim/saa/scorer.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/grid/occupancy_grid.h"
#include "core/saa/front_end.h"
#include "core/stereo/reproject.h"

namespace saa::sim {
namespace {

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

// The ROI cells (ascending, each once) holding points_W, seen in the G of X_GW.
std::vector<int> RoiCells(const std::vector<Eigen::Vector3d>& points_W, const Eigen::Isometry3d& X_GW,
                          const grid::GridLayout& L) {
  std::vector<int> cells;
  for (const Eigen::Vector3d& p_W : points_W) {
    const Eigen::Vector3d q = (X_GW * p_W + L.roi_half_m) / L.roi_cell_m;
    const Eigen::Vector3i ijk(static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())),
                              static_cast<int>(std::floor(q.z())));
    if ((ijk.array() >= 0).all() && (ijk.array() < L.roi_dims.array()).all()) cells.push_back(L.RoiIndex(ijk));
  }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

}  // namespace

Scorer::Scorer(StereoStage& stereo, const Scenario& sc)
    : stereo_(stereo), sc_(sc), layout_(grid::MakeGridLayout(sc.saa.common.grid)) {}

void Scorer::Score(PerceptionFrame* f, const Frame& frame, const Decision& dec, bool keep_images) {
  FrameTruth& truth = f->truth;
  if (f->dropped || !truth.scored) return;
  const std::span<const geometry::StereoRig> rigs = frame.rigs;
  const grid::GridParams& gp = sc_.saa.common.grid;
  const grid::GridLayout& L = layout_;

  std::vector<cv::Mat1f> truth_disp;
  for (size_t i = 0; i < rigs.size(); ++i) {
    truth_disp.push_back(stereo::DisparityFromDepth(truth.depth_m[i], rigs[i].camera.f_px, rigs[i].baseline_m));
    f->stereo_scores.push_back(stereo::ScoreDisparity(truth.disparities[i], truth_disp[i]));
  }

  // The frame's grid frame G, from the pose the algorithm was given.
  const Eigen::Isometry3d X_WG = GridFrame(frame.R_WB, frame.p_WB);
  const Eigen::Isometry3d X_GW = X_WG.inverse();
  // Occupied ROI cells of disparities seen with the true attitude, in this frame's G
  // (truth: false, with the attitude the algorithm was given, in its own G).
  std::vector<Eigen::Vector3d> pts;
  auto occupied = [&](std::span<const cv::Mat1f> ds, bool truth_attitude) {
    PointsInGrid(rigs, ds, truth_attitude ? truth.R_WB : frame.R_WB, gp.outer_range_m, pts);
    if (truth_attitude) {
      const Eigen::Matrix3d R_GdG = X_GW.linear() * GridFrame(truth.R_WB, truth.p_WB).linear();
      for (auto& p : pts) p = R_GdG * p;
    }
    return grid::BuildOccupancyGrid(pts, -frame.altitude_m, gp).roi_occupied;
  };
  const std::vector<int> probable_cells = RoiCells(dec.detections.probable_W, X_GW, L);
  const std::vector<int> truth_cells = occupied(truth_disp, true);
  f->probable_cells = static_cast<int>(probable_cells.size());
  f->truth_cells = static_cast<int>(truth_cells.size());
  f->probable_matched = MatchedWithinOne(probable_cells, truth_cells, L);
  f->truth_matched = MatchedWithinOne(truth_cells, probable_cells, L);

  if (!truth.clean.empty()) {
    // The frame's occupied cells, before the shadow pass overwrites its disparities.
    const std::vector<int> noisy_cells = occupied(frame.disparities, false);
    stereo::StageTimes ignored;
    const std::vector<int> clean_cells = occupied(stereo_.Match(truth.clean, &ignored), true);
    // Within one cell, as the OG scores: a real object's edge cell whose count
    // crosses the threshold in one pass and not the other is not noise.
    const std::set<int> probable_set(probable_cells.begin(), probable_cells.end());
    const std::vector<char> near_clean = WithinOneOf(clean_cells, L);
    for (int c : noisy_cells) {
      if (near_clean[c]) continue;
      ++f->noise_cells;
      f->noise_rejected += probable_set.count(c) == 0;
    }
  }
  if (keep_images) f->truth_disparities = truth_disp;
  truth = FrameTruth{};
}

}  // namespace saa::sim
