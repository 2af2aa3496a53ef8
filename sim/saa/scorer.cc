#include "sim/saa/scorer.h"

#include <set>

#include "core/grid/occupancy_grid.h"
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

}  // namespace

void Scorer::Score(PerceptionFrame* f, bool keep_images) {
  FrameTruth& truth = f->truth;
  if (f->dropped || !truth.scored) return;
  const std::vector<geometry::StereoRig>& rigs = pipeline_.rigs();
  const grid::GridParams& gp = sc_.saa.params.grid;
  const Decision& dec = f->decision;
  const grid::GridLayout& L = dec.grid.grid.layout;
  const double ground_z_G = -truth.altitude_m;

  std::vector<cv::Mat1f> truth_disp;
  for (size_t i = 0; i < rigs.size(); ++i) {
    truth_disp.push_back(stereo::DisparityFromDepth(truth.depth_m[i], rigs[i].camera.f_px, rigs[i].baseline_m));
    f->stereo_scores.push_back(stereo::ScoreDisparity(truth.disparities[i], truth_disp[i]));
  }

  // Occupied ROI cells of disparities seen with the true attitude, in this decision's G.
  const Eigen::Isometry3d X_GW = dec.X_WG.inverse();
  const Eigen::Matrix3d R_GdG = X_GW.linear() * Pipeline::GridFrame(truth.R_WB, truth.p_WB).linear();
  auto occupied = [&](const std::vector<cv::Mat1f>& ds) {
    std::vector<Eigen::Vector3d> pts = pipeline_.PointsInGrid(ds, truth.R_WB);
    for (auto& p : pts) p = R_GdG * p;
    return grid::BuildOccupancyGrid(pts, ground_z_G, gp).roi_occupied;
  };

  std::vector<int> probable_cells;
  for (size_t i = 0; i < dec.grid.cc.kept.size(); ++i) {
    if (dec.temporal.probable[i]) probable_cells.push_back(dec.grid.cc.kept[i]);
  }
  const std::vector<int> truth_cells = occupied(truth_disp);
  f->probable_cells = static_cast<int>(probable_cells.size());
  f->truth_cells = static_cast<int>(truth_cells.size());
  f->probable_matched = MatchedWithinOne(probable_cells, truth_cells, L);
  f->truth_matched = MatchedWithinOne(truth_cells, probable_cells, L);

  if (!truth.clean.empty()) {
    StageTimes ignored;
    const std::vector<int> clean_cells = occupied(pipeline_.Match(truth.clean, &ignored));
    // Within one cell, as the OG scores: a real object's edge cell whose count
    // crosses the threshold in one pass and not the other is not noise.
    const std::set<int> probable_set(probable_cells.begin(), probable_cells.end());
    const std::vector<char> near_clean = WithinOneOf(clean_cells, L);
    for (int c : dec.grid.grid.roi_occupied) {
      if (near_clean[c]) continue;
      ++f->noise_cells;
      f->noise_rejected += probable_set.count(c) == 0;
    }
  }
  if (keep_images) f->truth_disparities = truth_disp;
  truth = FrameTruth{};
}

}  // namespace saa::sim
