// 3D connected-component labelling of the occupied ROI cells and removal of the
// components with fewer than n cells (Godaliyadda et al., "A Sense and Avoid Algorithm using Surround Stereo Vision for Drones", noise filtering; Algorithm 1 step 2).
#include "core/grid/connected_components.h"

#include <array>
#include <cstdlib>
#include <stdexcept>

namespace saa::grid {

CcResult FilterConnectedComponents(const OccupancyGrid& og, const CcParams& params) {
  CcResult result;
  CcWorkspace work;
  FilterConnectedComponents(og, params, result, work);
  return result;
}

void FilterConnectedComponents(const OccupancyGrid& og, const CcParams& params, CcResult& result,
                               CcWorkspace& work) {
  result.kept.clear();
  result.removed.clear();
  result.components = 0;
  if (!params.enabled) {
    result.kept.assign(og.roi_occupied.begin(), og.roi_occupied.end());
    return;
  }
  // Neighbour offsets: 6 = |di|+|dj|+|dk| <= 1 (faces), 18 = <= 2 (+ edges), 26 = <= 3.
  int max_l1 = 0;
  switch (params.connectivity) {
    case 6:
      max_l1 = 1;
      break;
    case 18:
      max_l1 = 2;
      break;
    case 26:
      max_l1 = 3;
      break;
    default:
      throw std::invalid_argument("grid: CC connectivity must be 6, 18 or 26");
  }
  std::array<Eigen::Vector3i, 26> offsets;
  int num_offsets = 0;
  for (int dk = -1; dk <= 1; ++dk) {
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int l1 = std::abs(di) + std::abs(dj) + std::abs(dk);
        if (l1 > 0 && l1 <= max_l1) offsets[num_offsets++] = Eigen::Vector3i(di, dj, dk);
      }
    }
  }

  const GridLayout& L = og.layout;
  // label[idx]: -1 not occupied, 0 occupied and not yet reached, c > 0 component c.
  std::vector<int>& label = work.label;
  label.assign(L.roi_cells(), -1);
  for (int idx : og.roi_occupied) label[idx] = 0;
  std::vector<int>& size_of_label = work.size_of_label;  // [c] = cells in component c
  size_of_label.assign(1, 0);
  std::vector<int>& queue = work.queue;  // breadth-first frontier, reused per component
  for (int seed : og.roi_occupied) {
    if (label[seed] != 0) continue;
    const int c = static_cast<int>(size_of_label.size());
    queue.clear();
    queue.push_back(seed);
    label[seed] = c;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const Eigen::Vector3i ijk = L.RoiIjk(queue[head]);
      for (int o = 0; o < num_offsets; ++o) {
        const Eigen::Vector3i n = ijk + offsets[o];
        if ((n.array() < 0).any() || (n.array() >= L.roi_dims.array()).any()) continue;
        const int nidx = L.RoiIndex(n);
        if (label[nidx] != 0) continue;
        label[nidx] = c;
        queue.push_back(nidx);
      }
    }
    size_of_label.push_back(static_cast<int>(queue.size()));
  }
  result.components = static_cast<int>(size_of_label.size()) - 1;
  // roi_occupied is ascending, so kept and removed come out ascending too.
  for (int idx : og.roi_occupied) {
    (size_of_label[label[idx]] >= params.min_cells ? result.kept : result.removed).push_back(idx);
  }
}

}  // namespace saa::grid
