// Objects by 26-connected components of the probable ROI cells (see objects.h).
#include "core/predict/objects.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "core/util/reuse.h"

namespace saa::predict {
namespace {

// sorted = cells, ascending without duplicates. Throws for an index outside [0, n).
void SortCells(std::span<const int> cells, int n, std::vector<int>& sorted) {
  sorted.assign(cells.begin(), cells.end());
  for (int c : sorted) {
    if (c < 0 || c >= n) throw std::invalid_argument("GroupObjects: cell index outside the ROI");
  }
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
}

// Labels seed's 26-connected component id (unlabelled cells are -1) by a depth-first
// flood, appending its cells to out in the order they are taken off the stack.
void FloodComponent(int seed, int id, const grid::GridLayout& layout, std::vector<int>& label,
                    std::vector<int>& stack, std::vector<int>& out) {
  const Eigen::Vector3i dims = layout.roi_dims;
  label[seed] = id;
  stack.assign(1, seed);
  while (!stack.empty()) {
    const int c = stack.back();
    stack.pop_back();
    out.push_back(c);
    const Eigen::Vector3i ijk = layout.RoiIjk(c);
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3i q = ijk + Eigen::Vector3i(dx, dy, dz);
          if ((q.array() < 0).any() || (q.array() >= dims.array()).any()) continue;
          const int qi = layout.RoiIndex(q);
          if (label[qi] == -1) {
            label[qi] = id;
            stack.push_back(qi);
          }
        }
      }
    }
  }
}

// obj's centroid, nearest cell, extent and cells in W, from its sorted cells
// (centres_G: a buffer for their centres in G).
void Describe(const grid::GridLayout& layout, const Eigen::Isometry3d& X_WG, const ObjectParams& params,
              Object& obj, std::vector<Eigen::Vector3d>& centres_G) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double best = std::numeric_limits<double>::infinity();
  centres_G.clear();
  for (int c : obj.cells) {
    const Eigen::Vector3d p_G = layout.RoiCentre(c);
    centres_G.push_back(p_G);
    sum += p_G;
    const double r = p_G.norm();
    if (r < best) {  // strict: ties go to the smaller index
      best = r;
      obj.nearest_G = p_G;
    }
  }
  obj.centroid_G = sum / static_cast<double>(obj.cells.size());
  double rmax = 0;
  for (const Eigen::Vector3d& p_G : centres_G) {
    rmax = std::max(rmax, (p_G - obj.centroid_G).norm());
    obj.cells_W.push_back(X_WG * p_G);
  }
  obj.extent_m = rmax + params.extent_pad_cells * layout.roi_cell_m;
  obj.nearest_range_m = best;
  obj.centroid_W = X_WG * obj.centroid_G;
  obj.nearest_W = X_WG * obj.nearest_G;
}

}  // namespace

Eigen::Isometry3d GridPose(double yaw_rad, const Eigen::Vector3d& p_WB) {
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WG.translation() = p_WB;
  return X_WG;
}

std::vector<Object> GroupObjects(std::span<const int> cells, const grid::GridLayout& layout,
                                 const Eigen::Isometry3d& X_WG, const ObjectParams& params) {
  std::vector<Object> objects;
  ObjectWorkspace work;
  GroupObjects(cells, layout, X_WG, params, objects, work);
  return objects;
}

void GroupObjects(std::span<const int> cells, const grid::GridLayout& layout, const Eigen::Isometry3d& X_WG,
                  const ObjectParams& params, std::vector<Object>& objects, ObjectWorkspace& work) {
  if (!(params.extent_pad_cells >= 0))
    throw std::invalid_argument("GroupObjects: extent_pad_cells must be >= 0");
  const int n = layout.roi_cells();
  std::vector<int>& sorted = work.sorted;
  SortCells(cells, n, sorted);

  // Dense labels over the ROI: -2 not a cell, -1 unlabelled cell, >= 0 component. The
  // ROI is a few thousand cells, so a dense array is cheaper than a hash set.
  std::vector<int>& label = work.label;
  label.assign(n, -2);
  for (int c : sorted) label[c] = -1;
  // Objects are filled in place: an element kept from an earlier frame keeps its
  // vectors' storage.
  size_t count = 0;
  for (int seed : sorted) {
    if (label[seed] != -1) continue;
    const int id = static_cast<int>(count);
    if (count == objects.size()) ResizeReusing(objects, count + 1, work.spare);
    Object& obj = objects[count++];
    obj.cells.clear();
    obj.cells_W.clear();
    obj.cells.reserve(work.max_cells);
    obj.cells_W.reserve(work.max_cells);
    FloodComponent(seed, id, layout, label, work.stack, obj.cells);
    std::sort(obj.cells.begin(), obj.cells.end());
    work.max_cells = std::max(work.max_cells, obj.cells.size());
    Describe(layout, X_WG, params, obj, work.centres_G);
  }
  ResizeReusing(objects, count, work.spare);
}

}  // namespace saa::predict
