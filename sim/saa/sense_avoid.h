// The SAA in the closed loop: a perception frame at each perception tick, scored
// against ground truth when the metrics need it, its decision acting on the guidance
// after the latency (Godaliyadda, Kwon, Moore, Cheng, "A Sense and Avoid Algorithm
// using Surround Stereo Vision for Drones", Algorithm 1), and diagnostic images.
#pragma once

#include <deque>
#include <memory>
#include <utility>

#include <mujoco/mujoco.h>

#include "core/guidance/guidance.h"
#include "core/guidance/predictive_guidance.h"
#include "sim/saa/diagnostics.h"
#include "sim/saa/perception.h"
#include "sim/saa/saa_metrics.h"
#include "sim/scenario/scenario.h"
#include "sim/saa/scorer.h"
#include "sim/saa/taxonomy.h"
#include "sim/world/world.h"

namespace saa::sim {

class SenseAvoid {
 public:
  // Throws InputError if the vehicle has no stereo pairs.
  // images: which frames get diagnostic images, written into images_dir.
  SenseAvoid(const mjModel* m, const Vehicle& vehicle, const Scenario& sc, ImageMode images,
             const std::string& images_dir, SaaMetrics* metrics);

  // What the loop must fly: base itself in the paper mode; in the predictive mode a
  // wrapper of it (guidance::PredictiveGuidance, owned here) that flies the evasions and
  // governs the speed. base must outlive this.
  guidance::Guidance& Guide(guidance::Guidance& base);
  // Decisions whose latency has passed by time t (within half a physics step dt) act on
  // guide (what Guide returned).
  void Act(double t, double dt, const control::BodyState& s, guidance::Guidance& guide);
  // A perception frame at d's time, heading for target_W (the guidance's W_n).
  void Frame(mjData* d, const control::BodyState& s, const Eigen::Vector3d& target_W);
  // After each physics step (the desynchronised right cameras' history).
  void AfterStep(const mjData* d) { perception_.RecordState(d); }

  Renderer& renderer() { return perception_.renderer(); }
  // Where each frame goes after its decision for the failure taxonomy (null: nowhere).
  void set_taxonomy(Taxonomy* t) { taxonomy_ = t; }

 private:
  const Scenario& sc_;
  ImageMode images_;
  SaaMetrics& metrics_;
  Perception perception_;
  Scorer scorer_;
  std::unique_ptr<Diagnostics> diagnostics_;  // when images are asked for
  Taxonomy* taxonomy_ = nullptr;              // off the decision path, like the scorer
  std::unique_ptr<guidance::PredictiveGuidance> predictive_;  // predictive mode: set by Guide
  std::deque<std::pair<double, Decision>> pending_;  // (when it acts [s], decision), oldest first
};

}  // namespace saa::sim
