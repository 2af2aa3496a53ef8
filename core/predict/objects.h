// Objects of one frame for the predictive SAA: the probable ROI cells of the SAA paper's
// temporal filter (Godaliyadda, Kwon, Moore, Cheng, "A Sense and Avoid Algorithm using
// Surround Stereo Vision for Drones", Algorithm 1 step 9's O~_n) grouped into objects by
// their 26-connected components, the same connectivity as the paper's noise filter
// (Algorithm 1 step 2), so that one physical obstacle is one object to track.
//
// Each object has its cells, their centroid, the cell nearest the drone and an extent
// rho, the radius of a sphere about the centroid that holds every cell. The grid frame G
// is drone-centred, gravity-aligned and turns with the drone's yaw only, so with the
// known pose the world position of a G point is p_W = p_WB + R_yaw p_G, i.e. X_WG p_G.
#pragma once

#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "core/grid/occupancy_grid.h"

namespace saa::predict {

struct ObjectParams {
  // rho = max |c_i - centroid| + pad * D_grid. A cell centre lies within half a cell of
  // the surface whose points filled it, so half a cell keeps the sphere around the
  // surface without inflating it to the cell's half diagonal (0.87 cells).
  double extent_pad_cells = 0.5;
};

struct Object {
  std::vector<int> cells;                                // ROI linear indices, ascending
  std::vector<Eigen::Vector3d> cells_W;                  // their centres in W, same order [m]
  Eigen::Vector3d centroid_G = Eigen::Vector3d::Zero();  // mean of the cell centres, G [m]
  Eigen::Vector3d centroid_W = Eigen::Vector3d::Zero();  // the same in W [m]
  Eigen::Vector3d nearest_G = Eigen::Vector3d::Zero();   // cell centre nearest the drone, G [m]
  Eigen::Vector3d nearest_W = Eigen::Vector3d::Zero();   // the same in W [m]
  double nearest_range_m = 0;  // |nearest_G|: distance from the drone to that centre [m]
  double extent_m = 0;         // rho: bounding-sphere radius about the centroid [m]
};

// Groups ROI cells (linear indices into layout, any order, duplicates ignored) into
// their 26-connected components, ordered by each component's smallest cell index.
// X_WG is the frame's grid pose (rotation about z by the yaw, origin p_WB). Throws
// std::invalid_argument for an index outside the ROI or a negative pad.
std::vector<Object> GroupObjects(std::span<const int> cells, const grid::GridLayout& layout,
                                 const Eigen::Isometry3d& X_WG, const ObjectParams& params = {});

// GroupObjects' buffers, kept between frames.
struct ObjectWorkspace {
  std::vector<int> sorted, label, stack;
  std::vector<Eigen::Vector3d> centres_G;
  std::vector<Object> spare;  // objects of earlier frames not needed now (core/util/reuse.h)
  size_t max_cells = 0;       // the most cells an object has had: each object's lists reserve it
};
// The same into objects, whose elements (and their vectors) keep their storage: with
// work's buffers, no allocation once they have met a frame's sizes.
void GroupObjects(std::span<const int> cells, const grid::GridLayout& layout, const Eigen::Isometry3d& X_WG,
                  const ObjectParams& params, std::vector<Object>& objects, ObjectWorkspace& work);

// The grid pose of a drone at p_WB with heading yaw_rad: G turns with the yaw only.
Eigen::Isometry3d GridPose(double yaw_rad, const Eigen::Vector3d& p_WB);

}  // namespace saa::predict
