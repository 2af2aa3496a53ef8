// Algorithm 1 of Godaliyadda, Kwon, Moore, Cheng, "A Sense and Avoid Algorithm using
// Surround Stereo Vision for Drones", in one place: three stereo pairs' images to an
// avoid decision. Per perception frame:
//   1. stereo per pair (the census matcher, or any stereo::StereoMatcher), reprojection of valid pixels into the grid frame G
//      (equations 1-2, step 1, all pairs into one cloud);
//   2. the non-uniform OG and the connected-component filter (step 2);
//   3. the temporal filter (steps 3-9, equations 3-6);
//   4. threats in the safety bubble and the avoid search (steps 10-19, eqs. 7-8); or, in
//      the predictive mode, the probable cells to objects, tracks, closest-approach
//      threats, an evasion by predicted clearance and the speed governor's free
//      distances (core/predict/predictive_saa.h) in place of step 4.
// The pipeline sees images, camera models, its own attitude, position, velocity and
// altitude, and the waypoint: no ground truth and no simulator types.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "core/avoid/avoid.h"
#include "core/geometry/camera.h"
#include "core/grid/grid_frame.h"
#include "core/predict/predictive_saa.h"
#include "core/stereo/block_matcher.h"
#include "core/stereo/matcher.h"
#include "core/tracking/temporal_filter.h"

namespace saa {

// The avoid stage: the paper's (steps 10-19 as written) or the predictive one.
enum class SaaMode { kPaper, kPredictive };

struct SaaParams {
  SaaMode mode = SaaMode::kPaper;     // the faithful algorithm unless asked
  stereo::MatcherParams stereo;       // census 9x9, Hamming 11x11, D = 64
  grid::GridParams grid;              // 0.5 m ROI, 2 m shell, 20 m range, threshold 20
  grid::CcParams cc;                  // 26-connected, drop components of < n cells
  tracking::TemporalParams temporal;  // T = 0.01, L = 5
  avoid::AvoidParams avoid;           // s = 1.5 m, lattice D_grid / 2
  // Avoid setpoints stay at least this high above the ground [m]: the vehicle's
  // half-height plus the ground-drop margin, with room for tracking error.
  double min_altitude_m = 1.0;
  predict::PredictiveParams predict;  // the predictive mode's stages (its min_altitude_m is the one above)
  // Pairs matched at once, each thread with its own matcher. 1: all in the calling
  // thread, as a batch of one process per core wants; up to one per pair cuts a single
  // run's stereo latency. The disparities are the same for any count. The pipeline
  // starts its threads once and keeps them until it is destroyed.
  int threads = 1;
};

// Makes one stereo matcher: the Pipeline makes one per stereo thread.
using MatcherFactory = std::function<std::unique_ptr<stereo::StereoMatcher>()>;

struct StereoImages {
  cv::Mat1b left, right;  // rectified gray pair, one rig
};

// What the drone knows at the frame's time stamp.
struct FrameInput {
  std::vector<StereoImages> pairs;                          // one per rig, the Pipeline's order
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();       // attitude (possibly noisy)
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();           // own position, world [m]
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();         // own velocity, world [m/s] (predictive mode)
  double t_s = 0;                                           // image time [s] (predictive mode)
  // The reference the controller flies at t_s (predictive mode: evasions start from it,
  // so p, v, a stay continuous); none: the measured p, v at rest acceleration.
  std::optional<predict::RefState> flown_reference;
  Eigen::Vector3d waypoint_W = Eigen::Vector3d::Zero();     // W_n, world [m]
  double altitude_m = 0;                                    // height of B above the ground [m]
  double cruise_speed_mps = 0;  // the guidance's cruise (predictive mode's early resume; 0: unknown) [m/s]
};

// Wall-clock time of each stage of one frame [ms].
struct StageTimes {
  double census_ms = 0, match_ms = 0;  // stereo, summed over the pairs
  double og_ms = 0;                    // reprojection and binning
  double cc_ms = 0, temporal_ms = 0, avoid_ms = 0;  // avoid: the paper's search, or all predictive stages
};

struct Decision {
  avoid::AvoidDecision avoid;  // kind, case, radius, setpoint in G, threats
  Eigen::Vector3d setpoint_W = Eigen::Vector3d::Zero();  // V^_{n+1} in the world [m]
  grid::GridFrame grid;         // OG, CC result, objects (centres in G)
  tracking::TemporalFrame temporal;  // per-object displacement, probability, verdict
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  // this frame's G
  int num_points = 0;           // reprojected points binned
  // Predictive mode: its decision (tracks, threats, evasion, free distances); avoid.kind
  // and setpoint_W above are its kind and setpoint, avoid.threats stays empty.
  std::optional<predict::PredictiveDecision> predictive;
  StageTimes times;
};

// Not copyable or movable: its stereo threads work on its own members.
class Pipeline {
 public:
  // Throws std::invalid_argument for bad parameters (from the stages; threads < 1).
  // make_matcher: the stereo stage; null for the census matcher of params.stereo.
  Pipeline(std::vector<geometry::StereoRig> rigs, const SaaParams& params, const MatcherFactory& make_matcher = nullptr);
  ~Pipeline();  // joins the stereo threads
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // Step 1's stereo: one disparity image per pair (kInvalidDisparity where none), the
  // pairs spread over params.threads threads; times sums the stages over the pairs.
  // The images are the pipeline's own, reused from frame to frame: the next Match
  // overwrites them. Callers may edit them in place; clone what is to be kept.
  std::vector<cv::Mat1f>& Match(const std::vector<StereoImages>& pairs, StageTimes* times);
  // The whole frame: Match, then Decide.
  const Decision& Process(const FrameInput& in);
  // Everything after stereo, for given disparities (noise may have been added); reads
  // no images from in. The decision is the pipeline's own, its vectors reused from
  // frame to frame: the next Process or Decide overwrites it, so copy what is to be
  // kept. Once the buffers have met a frame's sizes, a frame allocates nothing (paper
  // mode; the predictive mode: see PredictiveSaa::Step).
  const Decision& Decide(const std::vector<cv::Mat1f>& disparities, const FrameInput& in, StageTimes times = {});
  // A dropped frame: the temporal filter skips a slot.
  void SkipFrame() { temporal_.SkipFrame(); }

  // The grid frame G of a pose: at B, gravity-aligned, turning with B's yaw.
  static Eigen::Isometry3d GridFrame(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& p_WB);
  // Valid pixels of all pairs as points in the G of (R_WB, p_WB), beyond-range dropped,
  // in the pipeline's own buffer (its capacity reused): the next call overwrites it.
  const std::vector<Eigen::Vector3d>& PointsInGrid(const std::vector<cv::Mat1f>& disparities,
                                                   const Eigen::Matrix3d& R_WB);

  const std::vector<geometry::StereoRig>& rigs() const { return rigs_; }
  const SaaParams& params() const { return params_; }
  const tracking::TemporalFilter& temporal() const { return temporal_; }

 private:
  struct Workers;  // the stereo threads 1 .. n-1 (pipeline.cc)
  // Thread k's share of a Match: pairs k, k + n, ... with matcher k, its times summed.
  void MatchShare(size_t k, const std::vector<StereoImages>& pairs);

  std::vector<geometry::StereoRig> rigs_;
  SaaParams params_;
  std::vector<std::unique_ptr<stereo::StereoMatcher>> matchers_;  // one per stereo thread
  std::vector<stereo::StageTimes> thread_times_;  // each thread's stage times in the last Match
  std::unique_ptr<Workers> workers_;              // null with one stereo thread
  // Per-frame buffers, sized by the first frame and reused: the disparity images and
  // the point cloud are the largest allocations of a frame (3 x 300 KB, a few MB).
  std::vector<cv::Mat1f> disparities_;   // Match's output, one per pair
  std::vector<Eigen::Vector3d> points_;  // PointsInGrid's output, in G [m]
  Decision decision_;                    // Decide's output
  grid::CcWorkspace cc_work_;
  avoid::AvoidWorkspace avoid_work_;
  std::vector<int> probable_cells_;      // predictive mode: the probable ROI cells
  tracking::TemporalFilter temporal_;
  std::optional<predict::PredictiveSaa> predictive_;  // predictive mode only
  Eigen::Isometry3d previous_X_WG_ = Eigen::Isometry3d::Identity();  // G of frame n-1
};

}  // namespace saa
