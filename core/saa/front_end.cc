#include "core/saa/front_end.h"

#include <stdexcept>
#include <string>

#include "core/geometry/frames.h"
#include "core/stereo/reproject.h"
#include "core/util/stopwatch.h"

namespace saa {

Eigen::Isometry3d GridFrame(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& p_WB) {
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear() = Eigen::AngleAxisd(geometry::YawOf(R_WB), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WG.translation() = p_WB;
  return X_WG;
}

void PointsInGrid(std::span<const geometry::StereoRig> rigs, std::span<const cv::Mat1f> disparities,
                  const Eigen::Matrix3d& R_WB, double outer_range_m, std::vector<Eigen::Vector3d>& points) {
  if (disparities.size() != rigs.size()) {
    throw std::invalid_argument(std::to_string(disparities.size()) + " disparity images for " +
                                std::to_string(rigs.size()) + " rigs");
  }
  const Eigen::Matrix3d R_GB = GridFrame(R_WB, Eigen::Vector3d::Zero()).linear().transpose() * R_WB;
  points.clear();  // keeps the capacity
  for (size_t i = 0; i < rigs.size(); ++i) {
    Eigen::Isometry3d X_GC = rigs[i].X_BL;
    X_GC.linear() = R_GB * rigs[i].X_BL.linear();
    X_GC.translation() = R_GB * rigs[i].X_BL.translation();
    stereo::AppendPoints(disparities[i], rigs[i].camera, rigs[i].baseline_m, X_GC, points, outer_range_m);
  }
}

void DetectionsOf(const FrontEndFrame& f, Detections& out) {
  out.R_WG = f.X_WG.linear();
  out.cell_m = f.grid.grid.layout.roi_cell_m;
  out.probable_W.clear();
  out.improbable_W.clear();
  out.removed_W.clear();
  for (size_t i = 0; i < f.grid.objects_G.size() && i < f.temporal.probable.size(); ++i) {
    (f.temporal.probable[i] ? out.probable_W : out.improbable_W).push_back(f.X_WG * f.grid.objects_G[i]);
  }
  for (const Eigen::Vector3d& c : f.grid.removed_G) out.removed_W.push_back(f.X_WG * c);
}

FrontEnd::FrontEnd(std::vector<geometry::StereoRig> rigs, const FrontEndParams& params)
    : rigs_(std::move(rigs)), params_(params), temporal_(params.temporal) {
  (void)grid::MakeGridLayout(params_.grid);  // validates
}

const FrontEndFrame& FrontEnd::Process(std::span<const cv::Mat1f> disparities, const Eigen::Matrix3d& R_WB,
                                       const Eigen::Vector3d& p_WB, double altitude_m) {
  FrontEndFrame& out = frame_;
  out.X_WG = GridFrame(R_WB, p_WB);
  Stopwatch clock;
  PointsInGrid(rigs_, disparities, R_WB, params_.grid.outer_range_m, points_);
  out.num_points = static_cast<int>(points_.size());
  const double points_ms = clock.Lap();
  grid::GridFrameTimes grid_times;
  grid::BuildGridFrame(points_, -altitude_m, params_.grid, params_.cc, out.grid, cc_work_, &grid_times);
  out.times.og_ms = points_ms + grid_times.og_ms;
  out.times.cc_ms = grid_times.cc_ms;
  clock.Restart();
  // Frame n-1's G seen from frame n's G (for the ego-motion option).
  const Eigen::Isometry3d X_GnGp = out.X_WG.inverse() * previous_X_WG_;
  temporal_.Update(out.grid.objects_G, X_GnGp, out.temporal);
  previous_X_WG_ = out.X_WG;
  out.times.temporal_ms = clock.Lap();
  return out;
}

}  // namespace saa
