// The SAA in the closed loop: at each perception tick a frame rendered by the
// Perception goes to the algorithm the scenario chose (saa.algorithm, made from the
// registry), and its decision goes back to the loop, which applies it after the
// latency (core/saa/decision_guidance.h). Off the decision path, the frame and the
// decision are scored against ground truth, classified for the failure taxonomy,
// logged, and drawn into diagnostic images.
#pragma once

#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "core/saa/algorithm.h"
#include "sim/saa/diagnostics.h"
#include "sim/saa/perception.h"
#include "sim/saa/saa_metrics.h"
#include "sim/saa/scorer.h"
#include "sim/saa/taxonomy.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace saa::sim {

class SenseAvoid {
 public:
  // Makes the scenario's algorithm for the vehicle's rigs; run_dir: the run's output
  // folder ("" when none). Throws InputError if the vehicle has no stereo pairs or the
  // algorithm cannot be made from its parameters.
  SenseAvoid(const mjModel* m, const Vehicle& vehicle, const Scenario& sc, ImageMode images,
             const std::string& images_dir, const std::string& run_dir);

  // A perception frame at d's time, heading for target_W (the guidance's W_n) while the
  // guidance flies flown. Returns the decision (the algorithm's own, valid until the next
  // Frame: copy it to apply later), or nullptr when the frame was dropped. metrics and
  // taxonomy (null: none) are told of it.
  const Decision* Frame(mjData* d, const control::BodyState& s, const Eigen::Vector3d& target_W,
                        const predict::RefState& flown, SaaMetrics& metrics, Taxonomy* taxonomy);
  // After each physics step (the desynchronised right cameras' history).
  void AfterStep(const mjData* d) { perception_.RecordState(d); }

  Renderer& renderer() { return perception_.renderer(); }
  const Algorithm& algorithm() const { return *algorithm_; }
  const std::string& algorithm_name() const { return sc_.saa.algorithm; }

 private:
  const Scenario& sc_;
  ImageMode images_;
  Perception perception_;
  std::unique_ptr<Algorithm> algorithm_;
  Scorer scorer_;
  std::unique_ptr<Diagnostics> diagnostics_;  // when images are asked for
  PerceptionFrame record_;                    // the frame's record, its storage kept
};

}  // namespace saa::sim
