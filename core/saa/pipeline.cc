#include "core/saa/pipeline.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "core/stereo/reproject.h"

namespace saa {
namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Pipeline::Pipeline(std::vector<geometry::StereoRig> rigs, const SaaParams& params)
    : rigs_(std::move(rigs)), params_(params), matcher_(params.stereo), temporal_(params.temporal) {
  (void)grid::MakeGridLayout(params_.grid);  // validates
}

Eigen::Isometry3d Pipeline::GridFrame(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& p_WB) {
  // Heading of the body x axis projected on the ground plane.
  const double yaw = std::atan2(R_WB(1, 0), R_WB(0, 0));
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WG.translation() = p_WB;
  return X_WG;
}

std::vector<cv::Mat1f> Pipeline::Match(const std::vector<StereoImages>& pairs, StageTimes* times) {
  if (pairs.size() != rigs_.size()) {
    throw std::invalid_argument("Pipeline: " + std::to_string(pairs.size()) + " image pairs for " +
                                std::to_string(rigs_.size()) + " rigs");
  }
  std::vector<cv::Mat1f> disparities(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) {
    matcher_.Compute(pairs[i].left, pairs[i].right, disparities[i]);
    if (times) {
      times->census_ms += matcher_.last_times().census_ms;
      times->match_ms += matcher_.last_times().match_ms;
    }
  }
  return disparities;
}

std::vector<Eigen::Vector3d> Pipeline::PointsInGrid(const std::vector<cv::Mat1f>& disparities,
                                                    const Eigen::Matrix3d& R_WB) const {
  const Eigen::Matrix3d R_GB = GridFrame(R_WB, Eigen::Vector3d::Zero()).linear().transpose() * R_WB;
  std::vector<Eigen::Vector3d> pts;
  for (size_t i = 0; i < rigs_.size(); ++i) {
    // p_G = R_GB (p_BC + R_BC p_C): the rig's left camera pose in B, rotated into G.
    Eigen::Isometry3d X_GC = rigs_[i].X_BL;
    X_GC.linear() = R_GB * rigs_[i].X_BL.linear();
    X_GC.translation() = R_GB * rigs_[i].X_BL.translation();
    stereo::AppendPoints(disparities[i], rigs_[i].camera, rigs_[i].baseline_m, X_GC, pts,
                         params_.grid.outer_range_m);
  }
  return pts;
}

Decision Pipeline::Process(const FrameInput& in) {
  StageTimes times;
  const std::vector<cv::Mat1f> disparities = Match(in.pairs, &times);
  return Decide(disparities, in, times);
}

Decision Pipeline::Decide(const std::vector<cv::Mat1f>& disparities, const FrameInput& in, StageTimes times) {
  Decision out;
  out.X_WG = GridFrame(in.R_WB, in.p_WB);

  auto t0 = std::chrono::steady_clock::now();
  points_ = PointsInGrid(disparities, in.R_WB);
  out.num_points = static_cast<int>(points_.size());
  const grid::OccupancyGrid og = grid::BuildOccupancyGrid(points_, -in.altitude_m, params_.grid);
  times.og_ms = MsSince(t0);

  t0 = std::chrono::steady_clock::now();
  out.grid.cc = grid::FilterConnectedComponents(og, params_.cc);
  out.grid.grid = og;
  for (int idx : out.grid.cc.kept) out.grid.objects_G.push_back(og.layout.RoiCentre(idx));
  for (int idx : out.grid.cc.removed) out.grid.removed_G.push_back(og.layout.RoiCentre(idx));
  for (int idx : og.shell_occupied) out.grid.shell_occupied_G.push_back(og.layout.ShellCentre(idx));
  times.cc_ms = MsSince(t0);

  t0 = std::chrono::steady_clock::now();
  // Frame n-1's G seen from frame n's G (for the ego-motion option).
  const Eigen::Isometry3d X_GnGp = out.X_WG.inverse() * previous_X_WG_;
  out.temporal = temporal_.Update(out.grid.objects_G, X_GnGp);
  previous_X_WG_ = out.X_WG;
  times.temporal_ms = MsSince(t0);

  t0 = std::chrono::steady_clock::now();
  const Eigen::Vector3d waypoint_G = out.X_WG.inverse() * in.waypoint_W;
  avoid::AvoidParams avoid_params = params_.avoid;
  avoid_params.floor_z_G = params_.min_altitude_m - in.altitude_m;
  out.avoid = avoid::DecideAvoid(out.temporal.probable_objects_G, waypoint_G, avoid_params);
  out.setpoint_W = out.X_WG * out.avoid.setpoint_G;
  times.avoid_ms = MsSince(t0);
  out.times = times;
  return out;
}

}  // namespace saa
