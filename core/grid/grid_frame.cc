// OG plus CC filter for one frame (Godaliyadda et al., Algorithm 1 step 2).
#include "core/grid/grid_frame.h"

#include "core/util/stopwatch.h"

namespace saa::grid {

GridFrame BuildGridFrame(std::span<const Eigen::Vector3d> points_G, double ground_z_G,
                         const GridParams& grid_params, const CcParams& cc_params, GridFrameTimes* times) {
  GridFrame frame;
  CcWorkspace work;
  BuildGridFrame(points_G, ground_z_G, grid_params, cc_params, frame, work, times);
  return frame;
}

void BuildGridFrame(std::span<const Eigen::Vector3d> points_G, double ground_z_G,
                    const GridParams& grid_params, const CcParams& cc_params, GridFrame& frame,
                    CcWorkspace& work, GridFrameTimes* times) {
  Stopwatch clock;
  BuildOccupancyGrid(points_G, ground_z_G, grid_params, frame.grid);
  const double og_ms = clock.Lap();
  FilterConnectedComponents(frame.grid, cc_params, frame.cc, work);
  const GridLayout& L = frame.grid.layout;
  frame.objects_G.clear();
  for (int idx : frame.cc.kept) frame.objects_G.push_back(L.RoiCentre(idx));
  frame.removed_G.clear();
  for (int idx : frame.cc.removed) frame.removed_G.push_back(L.RoiCentre(idx));
  frame.shell_occupied_G.clear();
  for (int idx : frame.grid.shell_occupied) frame.shell_occupied_G.push_back(L.ShellCentre(idx));
  if (times) *times = {og_ms, clock.ms()};
}

}  // namespace saa::grid
