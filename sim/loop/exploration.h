// The simulator side of exploration mode (Koushan et al., "Autonomous Navigation and Mapping with a UAV"): renders the
// vehicle's depth camera for the core explorer, and scores what it mapped against
// the world's ground truth for the metrics. Ground truth never reaches the explorer.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include "core/explore/explorer.h"
#include "sim/world/ground_truth.h"
#include "sim/render/renderer.h"
#include "sim/scenario/scenario.h"

namespace saa::sim {

// What exploration needs from the world, bound once per scenario: the depth camera,
// and the ground truth for explored_fraction, the 2D cells free at flight height
// and 8-connected to the start.
struct ExplorationTruth {
  int cam_id = -1;                  // the depth camera
  std::vector<uint8_t> reachable;   // per 2D cell (explore::MakeGrid's layout)
  int count = 0;                    // reachable cells
};
// Throws InputError if the model has no such camera, or the start is off the map or
// inside an obstacle. d: any state of the model (obstacles are read at their poses in it).
ExplorationTruth BindExploration(const mjModel* m, mjData* d, const Scenario& sc, const GroundTruth& truth);

class Exploration {
 public:
  Exploration(const mjModel* m, const Scenario& sc, const GroundTruth& truth, const ExplorationTruth& bound);
  ~Exploration();

  // One depth frame at d's time: render, map, plan. renderer: a shared one (the
  // SAA's), or nullptr to use one of its own.
  void Frame(mjData* d, Renderer* renderer, const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W);

  explore::Explorer& explorer() { return explorer_; }
  // Share of ground-truth free cells reachable from the start that the 2D map knows.
  double ExploredFraction() const;

  // Metrics into j; files (name, bytes) for the run folder: map.bt, explored.csv,
  // map2d.png (grid, flown path, goals, replans), map3d_top.png (the 3D map's top
  // view by height), each with a title, axes in metres and a colour key.
  void Finish(const mjData* d, const std::vector<Eigen::Vector3d>& flown_W, nlohmann::json* j,
              std::vector<std::pair<std::string, std::string>>* files) const;

 private:
  const mjModel* m_;
  const Scenario& sc_;
  const GroundTruth& truth_;
  const ExplorationTruth& bound_;
  geometry::PinholeCamera camera_;
  explore::Explorer explorer_;
  std::unique_ptr<Renderer> own_renderer_;
  std::string explored_csv_;              // t, explored_fraction
  double render_ms_ = 0;                  // depth rendering, total [ms]
  int frames_ = 0;
};

}  // namespace saa::sim
