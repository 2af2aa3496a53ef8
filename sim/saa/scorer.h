// Scores perception frames against ground truth, off the decision path: the
// algorithm has decided before a score is computed, and nothing here feeds back.
//   - stereo: each pair's disparity from the loop's matcher against the truth
//     disparity of rendered depth;
//   - OG: the algorithm's probable detections (binned into the occupancy grid of
//     saa.grid in the frame's grid frame G) against the OG built the same way from truth
//     depth, each side matched within one cell (precision and recall);
//   - noise: the occupied cells of the frame's disparities with no occupied cell within
//     one cell in its noise-free shadow pass (clean images, true attitude), and how many
//     of them the algorithm did not report as probable.
#pragma once

#include "core/grid/occupancy_grid.h"
#include "core/saa/algorithm.h"
#include "core/saa/stereo_stage.h"
#include "sim/saa/perception.h"
#include "sim/scenario/scenario.h"

namespace saa::sim {

class Scorer {
 public:
  // stereo: the loop's matcher (for the shadow pass).
  Scorer(StereoStage& stereo, const Scenario& sc);

  // Whether the next perception frame is to be scored (and so rendered with its
  // truth): one in metrics.score_every_frames, counting every perception tick.
  bool ScoreNext() { return sc_.metrics.score_perception && frames_++ % sc_.metrics.score_every_frames == 0; }

  // Fills f's scores from f->truth, the frame the algorithm got and its decision, then
  // releases the truth. keep_images: also keep the truth disparities for the diagnostic
  // images. Runs the matcher again (the shadow pass): frame's disparities are read first.
  void Score(PerceptionFrame* f, const Frame& frame, const Decision& decision, bool keep_images);

 private:
  StereoStage& stereo_;
  const Scenario& sc_;
  grid::GridLayout layout_;
  long frames_ = 0;  // perception ticks so far
};

}  // namespace saa::sim
