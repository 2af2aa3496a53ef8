// Diagnostic images of perception frames, in the spirit of Figures 3-5 of
// Godaliyadda, Kwon, Moore, Cheng, "A Sense and Avoid Algorithm using Surround Stereo
// Vision for Drones": a 3D view of the algorithm's detections (probable cells red,
// improbable black, CC-removed grey) with the safety bubble, the drone, the waypoint and
// the avoid target, drawn by MuJoCo's renderer from a chase viewpoint, with its legend
// and a title with the decision and the algorithm's label columns;
// beside it a chase view of the world; below, each pair's stereo panel (left | ours |
// ground truth | error, titled, with colour bars in pixels).
#pragma once

#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "core/saa/algorithm.h"
#include "sim/saa/perception.h"

namespace saa::sim {

// Diagnostic images: none, at frames whose decision is not "continue", or every frame.
enum class ImageMode { kNone, kEvents, kEvery };

class Diagnostics {
 public:
  // columns: the algorithm's decisions.csv columns (those marked label go in the title).
  Diagnostics(const mjModel* m, int vehicle_body_id, std::string dir, double bubble_radius_m,
              std::vector<Column> columns);
  // Writes DIR/frame_<NNNN>_t<seconds>.png for frame f (its images kept) and its decision.
  void Write(mjData* d, Renderer& renderer, const std::vector<RigBinding>& rigs, const PerceptionFrame& f,
             const Decision& dec, const Eigen::Vector3d& waypoint_W);

 private:
  const mjModel* m_;
  int body_;
  std::string dir_;
  double bubble_m_;
  std::vector<Column> columns_;
  int frame_ = 0;
};

}  // namespace saa::sim
