// The SAA's senses in the simulator: at each perception frame, renders the vehicle's
// stereo pairs, applies the scenario's noise, runs the loop's stereo matcher when the
// algorithm reads disparities or the frame is scored, and hands the algorithm a
// saa::Frame (core/saa/algorithm.h). What ground truth a frame needs for scoring (truth
// depth, noise-free images) is kept beside it for the Scorer (sim/saa/scorer.h); it
// never reaches the algorithm.
#pragma once

#include <deque>
#include <memory>
#include <random>
#include <vector>

#include <mujoco/mujoco.h>

#include "core/saa/algorithm.h"
#include "core/saa/stereo_stage.h"
#include "core/stereo/score.h"
#include "sim/render/renderer.h"
#include "sim/scenario/scenario.h"
#include "sim/world/mujoco_model.h"
#include "sim/world/rig_discovery.h"

namespace saa::sim {

// Ground truth and noise-free inputs of one frame, for the scorer only.
struct FrameTruth {
  bool scored = false;                  // the frame was rendered for scoring
  std::vector<cv::Mat1f> depth_m;       // truth z-depth per left camera [m] (scored frames)
  std::vector<StereoImages> clean;      // noise-free pairs at the true time (noise on, scored frames)
  std::vector<cv::Mat1f> disparities;   // the matched disparities before injected blobs [px]
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();  // the true attitude
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();      // the position [m]
};

// One perception frame as the loop saw it, and its scores.
struct PerceptionFrame {
  double t = 0;            // image time [s]
  bool dropped = false;    // lost frame: no decision
  double render_ms = 0;    // rendering the algorithm's views (the scorer's truth views apart)
  stereo::StageTimes stereo_times;  // the loop's matcher, summed over the pairs (0 when it did not run)
  // Scores (sim/saa/scorer.h) of a scored frame.
  // Stereo against ground truth, per pair (before injected blobs).
  std::vector<stereo::DisparityScore> stereo_scores;
  // Probable cells vs the ground-truth OG, each side matched within one cell.
  int probable_cells = 0, probable_matched = 0;  // precision = matched / cells
  int truth_cells = 0, truth_matched = 0;        // recall = matched / cells
  // Noise cells: occupied ROI cells of this frame's disparities with no occupied cell
  // within one cell in its noise-free shadow pass (same frame, clean images, true
  // attitude).
  int noise_cells = 0, noise_rejected = 0;       // rejected: not among the algorithm's detections
  int blobs = 0;                                 // spurious blobs painted
  FrameTruth truth;                              // for the scorer; cleared after it
  // Kept for diagnostic images when asked.
  std::vector<cv::Mat1b> lefts;
  std::vector<cv::Mat1f> disparities, truth_disparities;
};

// The height of the highest upward-facing plane geom, the ground the drone knows its
// altitude above [m]; -inf when the world has none.
double GroundHeight(const mjModel* m);

class Perception {
 public:
  // Binds the vehicle's rigs; throws InputError if it has none.
  Perception(const mjModel* m, int vehicle_body_id, const Scenario& scenario);

  // Called after every physics step: keeps the state history that stereo
  // desynchronisation renders the right cameras from.
  void RecordState(const mjData* d);

  // One frame at d's time. s: the state the SAA is given (attitude noise is added here);
  // waypoint_W: the current target; flown: the reference being flown. match: run the
  // loop's matcher (Frame::disparities); with_truth: also keep what the scorer needs
  // (and match); keep_images: keep the pictures for diagnostics. Fills record; returns
  // the frame, whose images and disparities are the perception's own until the next
  // call, or nullptr when the frame was dropped.
  const Frame* Sense(mjData* d, const control::BodyState& s, const Eigen::Vector3d& waypoint_W,
                     const predict::RefState& flown, bool match, bool with_truth, bool keep_images,
                     PerceptionFrame* record);

  const std::vector<RigBinding>& rigs() const { return rigs_; }
  const std::vector<geometry::StereoRig>& camera_models() const { return models_; }
  Renderer& renderer() { return renderer_; }
  StereoStage& stereo() { return stereo_; }  // the loop's matcher (the scorer's shadow pass too)

 private:
  struct Snapshot {
    std::vector<double> qpos, mocap_pos, mocap_quat;
  };
  std::vector<StereoImages>& RenderPairs(mjData* d);
  // The scorer's views, rendered apart so they cost the frame's timing nothing:
  // truth depth per left camera and, with noise on (shadow), the noise-free pairs at
  // the true time. pairs: the frame's views, before noise.
  void RenderTruth(mjData* d, const std::vector<StereoImages>& pairs, bool shadow, FrameTruth* truth);
  // The loop's matcher on the frame's pairs, then the scenario's blobs painted in.
  void Match(bool with_truth, PerceptionFrame* record);

  const mjModel* m_;
  const Scenario& sc_;
  Renderer renderer_;
  std::vector<RigBinding> rigs_;
  std::vector<geometry::StereoRig> models_;  // rigs_' camera models
  StereoStage stereo_;
  std::mt19937_64 rng_;             // noise draws, seeded from the scenario
  std::deque<Snapshot> history_;    // last right_offset_steps states, oldest first
  std::vector<StereoImages> pairs_;  // RenderPairs' images, reused from frame to frame
  DataPtr stale_;                   // scratch data for desynchronised views
  double ground_z_ = 0;             // height of the ground plane [m]
  Frame frame_;                     // Sense's output
  long frames_ = 0;                 // perception ticks so far
};

}  // namespace saa::sim
