// The instantaneous non-uniform 3D occupancy grid (OG) of Godaliyadda et al., "A Sense and Avoid Algorithm using Surround Stereo Vision for Drones", "Constructing a
// 3D Non-Uniform Occupancy Grid", and Algorithm 1 step 2.
// Everything is in the grid frame G: drone at the origin, gravity-aligned, turning
// with the drone's yaw (x forward, y left, z up) [m].
//
// Layout (two flat grids, both indexed i + nx (j + ny k), x fastest):
//  - ROI: uniform fine cells of side roi_cell_m over the box [-h, h) per axis
//    (h = roi_half_extent_m; lower faces inclusive, upper exclusive).
//  - Shell: a uniform coarse grid of side shell_cell_m whose cell faces pass through
//    the ROI's faces, so the ROI is exactly a block of coarse cells; it extends
//    outward until it covers the outer range on every axis. A point inside the ROI
//    goes to its fine cell only; the coarse cells that make up the ROI are never
//    filled (they exist only to keep the shell a plain array).
//  - Points with |p_G| > outer_range_m (or not finite) are dropped.
// A cell is occupied (an "object") when its point count EXCEEDS the threshold.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace saa::grid {

struct GridParams {
  double roi_cell_m = 0.5;  // D_grid: the paper's 50 cm ROI spacing
  // +-6 m horizontally, +-3 m vertically.
  Eigen::Vector3d roi_half_extent_m{6.0, 6.0, 3.0};
  double shell_cell_m = 2.0;    // coarse 2 m cells outside the ROI
  double outer_range_m = 20.0;  // the OG reaches 20 m (stereo depth is poor beyond)
  bool drop_ground = true;      // else the floor is a permanent threat below altitude s
  double ground_margin_m = 0.3;  // 0.3 m above the ground absorbs stereo depth noise
  int count_threshold = 20;      // occupied when count > this: the paper's 20
  // Option: threshold(r) = max(floor, count_threshold * min(1, (r_ref / r)^2)) for a
  // cell centre at range r, since a surface at range r covers ~1/r^2 as many pixels.
  bool distance_scaled_threshold = false;  // off: the paper uses one threshold
  double threshold_ref_range_m = 6.0;  // the ROI's horizontal half extent: full threshold inside it
  double threshold_floor = 5.0;        // below ~5 points a cell is indistinguishable from speckle
};

// Memory budget of one frame's grids [bytes]: 2 GB, at 16 bytes a cell (its count,
// its component label and the filters' per-cell state, with room to spare).
inline constexpr double kGridMemoryBudgetBytes = 2147483648.0;
inline constexpr double kGridBytesPerCell = 16;

// The geometry of both grids, derived from GridParams by MakeGridLayout.
struct GridLayout {
  double roi_cell_m = 0;
  Eigen::Vector3d roi_half_m = Eigen::Vector3d::Zero();  // ROI half extents [m]
  Eigen::Vector3i roi_dims = Eigen::Vector3i::Zero();    // fine cells per axis
  double shell_cell_m = 0;
  Eigen::Vector3d shell_min_m = Eigen::Vector3d::Zero();  // lower corner of the coarse grid [m]
  Eigen::Vector3i shell_dims = Eigen::Vector3i::Zero();   // coarse cells per axis
  double outer_range_m = 0;

  // In 64 bits; MakeGridLayout keeps both within the memory budget, so they fit an int.
  int roi_cells() const {
    return static_cast<int>(int64_t{roi_dims.x()} * roi_dims.y() * roi_dims.z());
  }
  int shell_cells() const {
    return static_cast<int>(int64_t{shell_dims.x()} * shell_dims.y() * shell_dims.z());
  }
  // (i, j, k) of ROI linear index idx, and back.
  Eigen::Vector3i RoiIjk(int idx) const;
  int RoiIndex(const Eigen::Vector3i& ijk) const {
    return ijk.x() + roi_dims.x() * (ijk.y() + roi_dims.y() * ijk.z());
  }
  // Centre in G of ROI cell idx / shell cell idx [m].
  Eigen::Vector3d RoiCentre(int idx) const;
  Eigen::Vector3d ShellCentre(int idx) const;
};

// Throws std::invalid_argument unless the cell sizes are positive, each 2h is a whole
// number of fine AND of coarse cells, the outer range reaches beyond the ROI, and the
// cells of both grids together fit the memory budget (counted in double, then 64 bits).
GridLayout MakeGridLayout(const GridParams& params);

// Threshold a cell whose centre is at range_m must exceed (see GridParams).
double OccupancyThreshold(const GridParams& params, double range_m);

// One frame's OG: counts and the occupied cells, before the CC filter.
struct OccupancyGrid {
  GridLayout layout;
  std::vector<int> roi_counts;      // points per ROI cell, by linear index, size layout.roi_cells()
  std::vector<int> shell_counts;    // points per shell cell, size layout.shell_cells()
  std::vector<int> roi_occupied;    // linear indices of occupied ROI cells, ascending
  std::vector<int> shell_occupied;  // linear indices of occupied shell cells, ascending
  int dropped_range = 0;            // points beyond outer_range_m or not finite
  int dropped_ground = 0;           // points below ground_z_G + ground_margin_m (when drop_ground)
};

// Bins points_G [m] into the OG. ground_z_G is the ground height in G, i.e. minus the
// drone's altitude [m]. Throws std::invalid_argument on bad params (MakeGridLayout).
OccupancyGrid BuildOccupancyGrid(std::span<const Eigen::Vector3d> points_G, double ground_z_G,
                                 const GridParams& params);
// The same into og, whose vectors keep their storage: no allocation once they have
// met a frame's sizes.
void BuildOccupancyGrid(std::span<const Eigen::Vector3d> points_G, double ground_z_G,
                        const GridParams& params, OccupancyGrid& og);

}  // namespace saa::grid
