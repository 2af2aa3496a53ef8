// Scores perception frames against ground truth, off the decision path: the
// pipeline has decided before a score is computed, and nothing here feeds back.
//   - stereo: each pair's disparity against the truth disparity of rendered depth;
//   - OG: the frame's probable cells against the OG built the same way from truth
//     depth, each side matched within one cell (precision and recall);
//   - noise: the occupied cells of the frame with no occupied cell within one cell in
//     its noise-free shadow pass (clean images, true attitude), and how many of them
//     the connected-component and temporal filters rejected.
#pragma once

#include "core/saa/pipeline.h"
#include "sim/saa/perception.h"
#include "sim/scenario/scenario.h"

namespace saa::sim {

class Scorer {
 public:
  // pipeline: the one that decided (its cameras, and its matcher for the shadow pass).
  Scorer(Pipeline& pipeline, const Scenario& sc) : pipeline_(pipeline), sc_(sc) {}

  // Whether the next perception frame is to be scored (and so rendered with its
  // truth): one in metrics.score_every_frames, counting every perception tick.
  bool ScoreNext() { return sc_.metrics.score_perception && frames_++ % sc_.metrics.score_every_frames == 0; }

  // Fills f's scores from f.truth, then releases it. keep_images: also keep the
  // truth disparities for the diagnostic images.
  void Score(PerceptionFrame* f, bool keep_images);

 private:
  Pipeline& pipeline_;
  const Scenario& sc_;
  long frames_ = 0;  // perception ticks so far
};

}  // namespace saa::sim
