// Connected-component noise filter of Godaliyadda et al., "A Sense and Avoid Algorithm using Surround Stereo Vision for Drones" ("we first perform connected component
// analysis in the ROI and then filter out connected components that are smaller than
// a user selected threshold n"; Algorithm 1 step 2).
// ROI cells only: the shell is not filtered, as in the paper.
#pragma once

#include <vector>

#include "core/grid/occupancy_grid.h"

namespace saa::grid {

struct CcParams {
  bool enabled = true;    // Algorithm 1 step 2 marks it optional; on, as in the paper's results
  int connectivity = 26;  // face, edge and corner neighbours (6, 18 or 26)
  // n: components with FEWER cells than this are removed. 2 removes isolated single
  // cells only: at D_grid = 0.5 m a real small obstacle (a thrown ~0.4 m box, a thin
  // pole seen edge-on) may occupy just 2 cells, so a larger n would delete real
  // threats; stereo speckle that survives the count threshold is mostly single cells.
  int min_cells = 2;
};

struct CcResult {
  std::vector<int>
      kept;  // ROI linear indices of occupied cells in components of >= n cells, ascending
  std::vector<int> removed;  // ROI linear indices of occupied cells removed as noise, ascending
  int components = 0;        // connected components among the occupied ROI cells (0 when disabled)
};

// The labelling's buffers, kept between frames so that a frame allocates nothing.
struct CcWorkspace {
  std::vector<int> label;          // per ROI cell
  std::vector<int> size_of_label;  // cells per component
  std::vector<int> queue;          // breadth-first frontier
};

// Labels the components of og.roi_occupied and splits the cells into kept and removed.
// With params.enabled false every occupied ROI cell is kept. Throws
// std::invalid_argument if connectivity is not 6, 18 or 26.
CcResult FilterConnectedComponents(const OccupancyGrid& og, const CcParams& params);
// The same into out, with the buffers of work; both keep their storage.
void FilterConnectedComponents(const OccupancyGrid& og, const CcParams& params, CcResult& out,
                               CcWorkspace& work);

}  // namespace saa::grid
