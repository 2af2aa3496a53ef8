// Threat detection and the avoid search of Godaliyadda et al., "A Sense and Avoid Algorithm using Surround Stereo Vision for Drones" ("Object Avoidance Algorithm",
// eqs. 7-8; Algorithm 1 steps 10-19). Everything is in
// the grid frame G [m], with the drone V_n at the origin.
//
//  - A threat is a probable object O_i with |O_i| <= s (step 10).
//  - The search space S is the cubic lattice of spacing h centred on the drone,
//    restricted to |V| <= r (step 11's "r in S if D(V_n, r) <= s^2").
//  - Case 1 (eq. 7): among V in S(s) with |V - O_i| > s for every probable object,
//    the V nearest the waypoint W_n. (The paper writes D(V, O) > s^2 with D the
//    squared distance; we compare distances.)
//  - Case 2 (eq. 8): if none, s~ = min_i |V_n - O_i| replaces s in both the constraint
//    and the search radius (steps 15-16); if that fails too, the radius is halved
//    (clamped to the floor) until a search at the floor has failed; then brake.
//    Once the radius is below s~, V_n itself is clear, so a halved search always
//    succeeds (its answer may be V_n: hold position). Brake therefore happens only
//    when s~ <= the floor and the search at s~ fails.
//  - Ties in |W - V|^2 (exactly equal in double) go to the smaller |V| (the shorter
//    move), then to the first lattice point in (z, y, x) lexicographic order of its
//    integer coordinates, most negative first.
#pragma once

#include <cstdint>
#include <limits>

#include <span>
#include <vector>

#include <Eigen/Core>

namespace saa::avoid {

struct AvoidParams {
  double bubble_radius_m = 1.5;     // s: the paper's 1.5 m bubble
  double lattice_spacing_m = 0.25;  // h = D_grid / 2 with the paper's 50 cm grid
  double min_radius_m = 0.25;       // halving floor D_grid / 2: below h only V_n itself is left
  // Candidates below this height in G are not in S [m]. The drone knows its altitude
  // (as it does for the ground-drop step), and the ground is dropped from the OG, so
  // without it the search happily picks setpoints under the ground. -inf: the paper's S.
  double floor_z_G = -std::numeric_limits<double>::infinity();
};

enum class AvoidKind {
  kContinue,  // no threat: keep the previous trajectory toward the waypoint (step 19)
  kAvoid,     // move to setpoint_G (steps 13, 17)
  kBrake,     // no candidate at any radius: hold position
};

struct AvoidDecision {
  AvoidKind kind = AvoidKind::kContinue;
  int search_case = 0;  // 0 no search (continue), 1 case 1, 2 case 2 (eq. 8, then halving)
  // Bubble radius of the last search, its constraint and search radius [m]; s when continuing.
  double radius_m = 0;
  // V^_{n+1} [m]: the chosen candidate; the waypoint when continuing, 0 (hold) when braking.
  Eigen::Vector3d setpoint_G = Eigen::Vector3d::Zero();
  std::vector<int> threats;  // indices into the probable objects of those within s, ascending
};

// Indices of the probable objects with |O_i| <= bubble_radius_m (step 10).
std::vector<int> FindThreats(std::span<const Eigen::Vector3d> probable_objects_G,
                             double bubble_radius_m);
// The same into threats (cleared, storage kept).
void FindThreats(std::span<const Eigen::Vector3d> probable_objects_G, double bubble_radius_m,
                 std::vector<int>& threats);

// Memory budget of one search lattice with its sort keys [bytes]: 2 GB, at 44 bytes a
// point (the point, two squared distances and an order index).
inline constexpr double kLatticeMemoryBudgetBytes = 2147483648.0;
inline constexpr double kLatticeBytesPerPoint = 44;

// Points of the cube (2m + 1)^3 that bounds the lattice S of radius_m at spacing_m
// (m = floor(radius_m / spacing_m)), computed in 64 bits. Throws std::invalid_argument
// unless the radius is >= 0, the spacing > 0, both finite, and the cube fits the memory budget.
int64_t SearchLatticeSize(double radius_m, double spacing_m);

// The search space S: lattice points h (i, j, k) with |V| <= radius_m (1e-9 lattice
// units of slack so boundary points survive rounding), in (z, y, x) lexicographic order.
// Throws as SearchLatticeSize.
std::vector<Eigen::Vector3d> SearchLattice(double radius_m, double spacing_m);
// The same into lattice (cleared, storage kept).
void SearchLattice(double radius_m, double spacing_m, std::vector<Eigen::Vector3d>& lattice);

// The search's buffers, kept between frames so that a decision allocates nothing once
// they have met the largest lattice.
struct AvoidWorkspace {
  std::vector<Eigen::Vector3d> near, lattice;
  std::vector<double> to_w2, from_v2;
  std::vector<int> order;
};

// Steps 10-19 for one frame. probable_objects_G are the probable ROI objects [m] (the
// temporal filter's output); waypoint_G is W_n [m], anywhere. Throws
// std::invalid_argument unless s > 0, h > 0, the floor is > 0 and all inputs are finite.
AvoidDecision DecideAvoid(std::span<const Eigen::Vector3d> probable_objects_G,
                          const Eigen::Vector3d& waypoint_G, const AvoidParams& params = {});
// The same into out (its threats' storage kept), with the buffers of work.
void DecideAvoid(std::span<const Eigen::Vector3d> probable_objects_G, const Eigen::Vector3d& waypoint_G,
                 const AvoidParams& params, AvoidDecision& out, AvoidWorkspace& work);

}  // namespace saa::avoid
