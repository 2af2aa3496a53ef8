// One frame of Algorithm 1 step 2 (Godaliyadda, Kwon, Moore, Cheng, "A Sense and
// Avoid Algorithm using Surround Stereo Vision for Drones"): the non-uniform OG of the frame's points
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

// Wall-clock time of the two steps [ms].
struct GridFrameTimes {
  double og_ms = 0;  // binning into the OG
  double cc_ms = 0;  // the connected-component filter and the cell centres
};

// BuildOccupancyGrid then FilterConnectedComponents; throws as they do.
GridFrame BuildGridFrame(std::span<const Eigen::Vector3d> points_G, double ground_z_G,
                         const GridParams& grid_params, const CcParams& cc_params, GridFrameTimes* times = nullptr);
// The same into frame, with the labelling's buffers in work: both keep their storage, so
// a frame allocates nothing once they have met its sizes.
void BuildGridFrame(std::span<const Eigen::Vector3d> points_G, double ground_z_G,
                    const GridParams& grid_params, const CcParams& cc_params, GridFrame& frame,
                    CcWorkspace& work, GridFrameTimes* times = nullptr);

}  // namespace saa::grid
