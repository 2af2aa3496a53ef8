// Binning and thresholding of the non-uniform OG (Godaliyadda et al., "A Sense and Avoid Algorithm using Surround Stereo Vision for Drones", "Constructing a 3D
// Non-Uniform Occupancy Grid"; Algorithm 1 step 2). See occupancy_grid.h for the layout.
#include "core/grid/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace saa::grid {
namespace {

// Most cells along one axis: the budget's cells, so every count below fits an int.
constexpr double kMaxCells = kGridMemoryBudgetBytes / kGridBytesPerCell;

// Whole number of cells of side cell_m in length_m, or -1 if it is not whole (to 1e-9).
// Counts beyond the budget are returned as they are (in double) for the caller's check.
double WholeCells(double length_m, double cell_m) {
  const double n = length_m / cell_m;
  const double rounded = std::round(n);
  return std::abs(n - rounded) <= 1e-9 * std::max(1.0, n) ? rounded : -1;
}

[[noreturn]] void OverBudget(const char* what, double cells) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "grid: %s has %.3g cells, beyond the memory budget of 2 GB (at most %.0f cells of %.0f bytes)", what,
                cells, kMaxCells, kGridBytesPerCell);
  throw std::invalid_argument(buf);
}

// Cell of cell coordinate t (position / cell size from the grid's lower face) in a
// 1D grid of n cells; clamped, since t is inside up to rounding (and t >= 0 makes
// truncation the floor).
int ClampedCell(double t, int n) {
  return std::clamp(static_cast<int>(std::max(t, 0.0)), 0, n - 1);
}

}  // namespace

Eigen::Vector3i GridLayout::RoiIjk(int idx) const {
  const int nx = roi_dims.x(), ny = roi_dims.y();
  return {idx % nx, (idx / nx) % ny, idx / (nx * ny)};
}

Eigen::Vector3d GridLayout::RoiCentre(int idx) const {
  return -roi_half_m + roi_cell_m * (RoiIjk(idx).cast<double>().array() + 0.5).matrix();
}

Eigen::Vector3d GridLayout::ShellCentre(int idx) const {
  const int nx = shell_dims.x(), ny = shell_dims.y();
  const Eigen::Vector3d ijk(idx % nx, (idx / nx) % ny, idx / (nx * ny));
  return shell_min_m + shell_cell_m * (ijk.array() + 0.5).matrix();
}

GridLayout MakeGridLayout(const GridParams& params) {
  if (!(params.roi_cell_m > 0) || !(params.shell_cell_m > 0)) {
    throw std::invalid_argument("grid: roi_cell_m and shell_cell_m must be positive");
  }
  GridLayout layout;
  layout.roi_cell_m = params.roi_cell_m;
  layout.shell_cell_m = params.shell_cell_m;
  layout.roi_half_m = params.roi_half_extent_m;
  layout.outer_range_m = params.outer_range_m;
  if (!std::isfinite(params.roi_cell_m) || !std::isfinite(params.shell_cell_m) ||
      !std::isfinite(params.outer_range_m) || !params.roi_half_extent_m.allFinite()) {
    throw std::invalid_argument("grid: cell sizes, extents and the outer range must be finite");
  }
  // Cells per axis in double first, so that no count overflows before the budget check.
  Eigen::Vector3d fine_n, shell_n, beyond_n;
  for (int a = 0; a < 3; ++a) {
    const double h = params.roi_half_extent_m[a];
    const double fine = WholeCells(2 * h, params.roi_cell_m);
    const double coarse = WholeCells(2 * h, params.shell_cell_m);
    if (!(h > 0) || !(fine > 0) || !(coarse > 0)) {
      throw std::invalid_argument("grid: roi_half_extent_m[" + std::to_string(a) +
                                  "] must be positive and 2h a whole number of roi_cell_m and "
                                  "of shell_cell_m cells");
    }
    if (!(params.outer_range_m > h)) {
      throw std::invalid_argument("grid: outer_range_m must exceed every ROI half extent");
    }
    // Coarse cells beyond the ROI face on each side, enough to reach the outer range
    // (1e-9: an exact multiple, rounded up by a hair, must not add a cell).
    fine_n[a] = fine;
    beyond_n[a] = std::ceil((params.outer_range_m - h) / params.shell_cell_m - 1e-9);
    shell_n[a] = coarse + 2 * beyond_n[a];
  }
  const double roi_total = fine_n.prod(), shell_total = shell_n.prod();
  if (!(roi_total <= kMaxCells)) OverBudget("the ROI", roi_total);
  if (!(shell_total <= kMaxCells)) OverBudget("the shell", shell_total);
  if (!(roi_total + shell_total <= kMaxCells)) OverBudget("the ROI and shell together", roi_total + shell_total);
  for (int a = 0; a < 3; ++a) {
    layout.roi_dims[a] = static_cast<int>(fine_n[a]);
    layout.shell_dims[a] = static_cast<int>(shell_n[a]);
    layout.shell_min_m[a] = -params.roi_half_extent_m[a] - beyond_n[a] * params.shell_cell_m;
  }
  return layout;
}

double OccupancyThreshold(const GridParams& params, double range_m) {
  const double full = params.count_threshold;
  if (!params.distance_scaled_threshold || range_m <= params.threshold_ref_range_m) return full;
  const double ratio = params.threshold_ref_range_m / range_m;
  return std::max(params.threshold_floor, full * ratio * ratio);
}

OccupancyGrid BuildOccupancyGrid(std::span<const Eigen::Vector3d> points_G, double ground_z_G,
                                 const GridParams& params) {
  OccupancyGrid og;
  BuildOccupancyGrid(points_G, ground_z_G, params, og);
  return og;
}

void BuildOccupancyGrid(std::span<const Eigen::Vector3d> points_G, double ground_z_G,
                        const GridParams& params, OccupancyGrid& og) {
  og.layout = MakeGridLayout(params);
  og.roi_occupied.clear();
  og.shell_occupied.clear();
  og.dropped_range = og.dropped_ground = 0;
  const GridLayout& L = og.layout;
  og.roi_counts.assign(L.roi_cells(), 0);
  og.shell_counts.assign(L.shell_cells(), 0);

  const double range2 = L.outer_range_m * L.outer_range_m;
  const double ground_cut_z = ground_z_G + params.ground_margin_m;
  const double inv_fine = 1.0 / L.roi_cell_m, inv_coarse = 1.0 / L.shell_cell_m;
  const int fx = L.roi_dims.x(), fy = L.roi_dims.y(), fz = L.roi_dims.z();
  const int cx = L.shell_dims.x(), cy = L.shell_dims.y(), cz = L.shell_dims.z();
  for (const Eigen::Vector3d& p : points_G) {
    if (!(p.squaredNorm() <= range2)) {  // also drops NaN
      ++og.dropped_range;
      continue;
    }
    if (params.drop_ground && p.z() < ground_cut_z) {
      ++og.dropped_ground;
      continue;
    }
    // Fine-cell coordinates; the point is in the ROI iff all three lie in [0, n).
    const double u = (p.x() + L.roi_half_m.x()) * inv_fine;
    const double v = (p.y() + L.roi_half_m.y()) * inv_fine;
    const double w = (p.z() + L.roi_half_m.z()) * inv_fine;
    if (u >= 0 && u < fx && v >= 0 && v < fy && w >= 0 && w < fz) {
      ++og.roi_counts[ClampedCell(u, fx) + fx * (ClampedCell(v, fy) + fy * ClampedCell(w, fz))];
    } else {
      const int i = ClampedCell((p.x() - L.shell_min_m.x()) * inv_coarse, cx);
      const int j = ClampedCell((p.y() - L.shell_min_m.y()) * inv_coarse, cy);
      const int k = ClampedCell((p.z() - L.shell_min_m.z()) * inv_coarse, cz);
      ++og.shell_counts[i + cx * (j + cy * k)];
    }
  }

  // Occupied: count > threshold. A cell at or below the smallest threshold any range
  // can have is not occupied, so the range-dependent threshold is evaluated only above it.
  const double min_threshold =
      params.distance_scaled_threshold
          ? std::min<double>(params.count_threshold, params.threshold_floor)
          : params.count_threshold;
  for (int idx = 0; idx < L.roi_cells(); ++idx) {
    const int c = og.roi_counts[idx];
    if (c > 0 && c > min_threshold && c > OccupancyThreshold(params, L.RoiCentre(idx).norm())) {
      og.roi_occupied.push_back(idx);
    }
  }
  for (int idx = 0; idx < L.shell_cells(); ++idx) {
    const int c = og.shell_counts[idx];
    if (c > 0 && c > min_threshold && c > OccupancyThreshold(params, L.ShellCentre(idx).norm())) {
      og.shell_occupied.push_back(idx);
    }
  }
}

}  // namespace saa::grid
