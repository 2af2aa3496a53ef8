// Steps 1-9 of Algorithm 1 of Godaliyadda, Kwon, Moore, Cheng, "A Sense and Avoid
// Algorithm using Surround Stereo Vision for Drones", after stereo: every pair's valid
// disparities reprojected into the grid frame G (equations 1-2, all pairs into one
// cloud), the frame's non-uniform OG and its connected-component filter (step 2), and
// the temporal filter (steps 3-9, equations 3-6) marking each object probable or not.
// The paper's avoid search (core/saa/paper.h) and the predictive SAA (core/saa/
// predictive.h) both start from it.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "core/geometry/camera.h"
#include "core/grid/grid_frame.h"
#include "core/saa/algorithm.h"
#include "core/tracking/temporal_filter.h"

namespace saa {

struct FrontEndParams {
  grid::GridParams grid;              // 0.5 m ROI, 2 m shell, 20 m range, threshold 20
  grid::CcParams cc;                  // 26-connected, drop components of < n cells
  tracking::TemporalParams temporal;  // T = 0.01, L = 5
};

// Wall-clock time of the front end's stages of one frame [ms].
struct FrontEndTimes {
  double og_ms = 0;        // reprojection and binning
  double cc_ms = 0;        // the connected-component filter
  double temporal_ms = 0;  // the temporal filter
};

// One frame through the front end.
struct FrontEndFrame {
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  // this frame's G
  int num_points = 0;                // reprojected points binned
  grid::GridFrame grid;              // OG, CC result, objects (centres in G)
  tracking::TemporalFrame temporal;  // per-object displacement, probability, verdict
  FrontEndTimes times;
};

// The grid frame G of a pose: at B, gravity-aligned, turning with B's yaw.
Eigen::Isometry3d GridFrame(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& p_WB);

// Valid pixels of all pairs as points in the G of attitude R_WB, those beyond
// outer_range_m dropped, into points (cleared, capacity kept):
// p_G = R_GB (p_BC + R_BC p_C) with each rig's left camera pose in B.
void PointsInGrid(std::span<const geometry::StereoRig> rigs, std::span<const cv::Mat1f> disparities,
                  const Eigen::Matrix3d& R_WB, double outer_range_m, std::vector<Eigen::Vector3d>& points);

// The front end's verdicts as detections in W: the probable, improbable and
// CC-removed cells of a frame at their centres.
void DetectionsOf(const FrontEndFrame& f, Detections& out);

class FrontEnd {
 public:
  // Throws std::invalid_argument for bad parameters.
  FrontEnd(std::vector<geometry::StereoRig> rigs, const FrontEndParams& params);

  // One frame's disparities (one per rig) at the pose estimate (R_WB, p_WB) and height
  // above the ground. The frame is the front end's own, its vectors reused: the next
  // Process overwrites it. Once its buffers have met a frame's sizes, a frame allocates
  // nothing.
  const FrontEndFrame& Process(std::span<const cv::Mat1f> disparities, const Eigen::Matrix3d& R_WB,
                               const Eigen::Vector3d& p_WB, double altitude_m);
  // A dropped frame: the temporal filter skips a slot.
  void SkipFrame() { temporal_.SkipFrame(); }

  const std::vector<geometry::StereoRig>& rigs() const { return rigs_; }
  const FrontEndParams& params() const { return params_; }
  const tracking::TemporalFilter& temporal() const { return temporal_; }

 private:
  std::vector<geometry::StereoRig> rigs_;
  FrontEndParams params_;
  std::vector<Eigen::Vector3d> points_;  // the frame's cloud, in G [m]
  FrontEndFrame frame_;                  // Process's output
  grid::CcWorkspace cc_work_;
  tracking::TemporalFilter temporal_;
  Eigen::Isometry3d previous_X_WG_ = Eigen::Isometry3d::Identity();  // G of frame n-1
};

}  // namespace saa
