// The SAA's senses in the simulator: renders the vehicle's stereo pairs at each
// perception frame, applies the scenario's noise, runs the core pipeline, and
// scores what it saw against ground truth (rendered depth) for the metrics.
// Ground truth never reaches the pipeline: it only feeds the scores.
#pragma once

#include <deque>
#include <memory>
#include <random>
#include <vector>

#include <mujoco/mujoco.h>

#include "core/saa/pipeline.h"
#include "core/stereo/score.h"
#include "sim/render/renderer.h"
#include "sim/render/rig_discovery.h"
#include "sim/scenario.h"

namespace saa::sim {

// One perception frame and its scores.
struct PerceptionFrame {
  double t = 0;            // image time [s]
  bool dropped = false;    // lost frame: no decision
  Decision decision;       // the pipeline's output (empty when dropped)
  double render_ms = 0;    // rendering the views (all of them, truth and shadow included)
  // Stereo against ground truth, mean over the pairs (before injected blobs).
  std::vector<stereo::DisparityScore> stereo_scores;
  // Probable cells vs the ground-truth OG, each side matched within one cell.
  int probable_cells = 0, probable_matched = 0;  // precision = matched / cells
  int truth_cells = 0, truth_matched = 0;        // recall = matched / cells
  // Noise cells: occupied ROI cells of this frame with no occupied cell within one
  // cell in its noise-free shadow pass (same frame, clean images, true attitude).
  int noise_cells = 0, noise_rejected = 0;       // rejected: not probable after CC + temporal
  int blobs = 0;                                 // spurious blobs painted
  // Kept for diagnostic images when asked.
  std::vector<cv::Mat1b> lefts;
  std::vector<cv::Mat1f> disparities, truth_disparities;
};

class Perception {
 public:
  // Binds the vehicle's rigs; throws InputError if it has none.
  Perception(const mjModel* m, int vehicle_body_id, const Scenario& scenario);

  // Called after every physics step: keeps the state history that stereo
  // desynchronisation renders the right cameras from.
  void RecordState(const mjData* d);

  // One frame at d's time. R_WB, p_WB: the true pose (noise is added here);
  // waypoint_W: the current target. keep_images keeps the pictures for diagnostics.
  PerceptionFrame Process(mjData* d, const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& p_WB,
                          const Eigen::Vector3d& waypoint_W, bool keep_images);

  const std::vector<RigBinding>& rigs() const { return rigs_; }
  Renderer& renderer() { return renderer_; }
  double ground_z() const { return ground_z_; }

 private:
  struct Snapshot {
    std::vector<double> qpos, mocap_pos, mocap_quat;
  };
  std::vector<StereoImages> RenderPairs(mjData* d, bool want_depth, std::vector<cv::Mat1f>* depths,
                                        std::vector<cv::Mat1b>* right_now);

  const mjModel* m_;
  const Scenario& sc_;
  Renderer renderer_;
  std::vector<RigBinding> rigs_;
  Pipeline pipeline_;
  std::mt19937_64 rng_;             // noise draws, seeded from the scenario
  std::deque<Snapshot> history_;    // last right_offset_steps states, oldest first
  std::unique_ptr<mjData, void (*)(mjData*)> stale_;  // scratch data for desynchronised views
  double ground_z_ = 0;             // height of the ground plane [m]
};

}  // namespace saa::sim
