// One frame of Algorithm 1 step 2 (seed 000): the non-uniform OG of the frame's points
// followed by the connected-component filter, with the cell centres the later stages
// use (the temporal filter's objects O_i,n are the kept ROI cells at their centres).
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/grid/connected_components.h"
#include "core/grid/occupancy_grid.h"

namespace saa::grid {

struct GridFrame {
  OccupancyGrid grid;  // counts and occupied cells before the CC filter
  CcResult cc;         // which occupied ROI cells survived (cc.kept) and which were removed
  std::vector<Eigen::Vector3d> objects_G;         // centres of cc.kept, same order [m]
  std::vector<Eigen::Vector3d> removed_G;         // centres of cc.removed, same order [m]
  std::vector<Eigen::Vector3d> shell_occupied_G;  // centres of grid.shell_occupied, same order [m]
};

// BuildOccupancyGrid then FilterConnectedComponents; throws as they do.
GridFrame BuildGridFrame(std::span<const Eigen::Vector3d> points_G, double ground_z_G,
                         const GridParams& grid_params, const CcParams& cc_params);

}  // namespace saa::grid
