// Threats (Algorithm 1 step 10) and the avoid search, eqs. 7-8 (steps 11-17).
#include "core/avoid/avoid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <tuple>

namespace saa::avoid {
namespace {

// Eq. 7 at bubble radius r: the lattice point of S(r) nearest W with |V - O| > r for
// every object, or none.
std::optional<Eigen::Vector3d> SearchAtRadius(std::span<const Eigen::Vector3d> objects_G,
                                              const Eigen::Vector3d& waypoint_G, double r,
                                              double h, double floor_z_G, AvoidWorkspace& work) {
  // Only objects with |O| <= 2r can come within r of a candidate (|V| <= r).
  std::vector<Eigen::Vector3d>& near = work.near;
  near.clear();
  for (const Eigen::Vector3d& o : objects_G) {
    if (o.norm() <= 2 * r) near.push_back(o);
  }
  std::vector<Eigen::Vector3d>& lattice = work.lattice;
  SearchLattice(r, h, lattice);
  // Candidates by (|W - V|^2, |V|^2, lattice order), then the first clear one wins.
  std::vector<double>& to_w2 = work.to_w2;
  std::vector<double>& from_v2 = work.from_v2;
  to_w2.resize(lattice.size());
  from_v2.resize(lattice.size());
  for (std::size_t c = 0; c < lattice.size(); ++c) {
    to_w2[c] = (waypoint_G - lattice[c]).squaredNorm();
    from_v2[c] = lattice[c].squaredNorm();
  }
  std::vector<int>& order = work.order;
  order.resize(lattice.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return std::tie(to_w2[a], from_v2[a], a) < std::tie(to_w2[b], from_v2[b], b);
  });
  for (int c : order) {
    const Eigen::Vector3d& v = lattice[c];
    if (v.z() < floor_z_G) continue;
    // Distances, not squares: with r = s~ = |O_nearest| (eq. 8) V_n itself must fail exactly.
    const bool clear = std::all_of(near.begin(), near.end(),
                                   [&](const Eigen::Vector3d& o) { return (v - o).norm() > r; });
    if (clear) return v;
  }
  return std::nullopt;
}

}  // namespace

void FindThreats(std::span<const Eigen::Vector3d> probable_objects_G, double bubble_radius_m,
                 std::vector<int>& threats) {
  threats.clear();
  for (std::size_t i = 0; i < probable_objects_G.size(); ++i) {
    if (probable_objects_G[i].norm() <= bubble_radius_m) threats.push_back(static_cast<int>(i));
  }
}

std::vector<int> FindThreats(std::span<const Eigen::Vector3d> probable_objects_G,
                             double bubble_radius_m) {
  std::vector<int> threats;
  FindThreats(probable_objects_G, bubble_radius_m, threats);
  return threats;
}

int64_t SearchLatticeSize(double radius_m, double spacing_m) {
  // A zero radius (eq. 8 with an object at V_n) is the single point V_n.
  if (!(radius_m >= 0) || !(spacing_m > 0) || !std::isfinite(radius_m) || !std::isfinite(spacing_m)) {
    throw std::invalid_argument("avoid: the lattice radius must be >= 0, the spacing positive, both finite");
  }
  // In double first: the cube's side may be far beyond any integer type.
  const double side = 2 * std::floor(radius_m / spacing_m + 1e-9) + 1;
  const double points = side * side * side;
  const double max_points = kLatticeMemoryBudgetBytes / kLatticeBytesPerPoint;
  if (!(points <= max_points)) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "the search lattice (radius %g m at spacing %g m) has %.3g points, beyond the memory budget of "
                  "2 GB (at most %.0f points of %.0f bytes)",
                  radius_m, spacing_m, points, max_points, kLatticeBytesPerPoint);
    throw std::invalid_argument(buf);
  }
  return static_cast<int64_t>(points);
}

std::vector<Eigen::Vector3d> SearchLattice(double radius_m, double spacing_m) {
  std::vector<Eigen::Vector3d> lattice;
  SearchLattice(radius_m, spacing_m, lattice);
  return lattice;
}

void SearchLattice(double radius_m, double spacing_m, std::vector<Eigen::Vector3d>& lattice) {
  (void)SearchLatticeSize(radius_m, spacing_m);  // throws beyond the budget
  lattice.clear();
  const double r_units = radius_m / spacing_m;
  const double r2_units = r_units * r_units + 1e-9;
  const int64_t m = static_cast<int64_t>(std::floor(r_units + 1e-9));
  for (int64_t k = -m; k <= m; ++k) {
    for (int64_t j = -m; j <= m; ++j) {
      for (int64_t i = -m; i <= m; ++i) {
        if (static_cast<double>(i * i + j * j + k * k) <= r2_units)
          lattice.emplace_back(spacing_m * i, spacing_m * j, spacing_m * k);
      }
    }
  }
}

AvoidDecision DecideAvoid(std::span<const Eigen::Vector3d> probable_objects_G,
                          const Eigen::Vector3d& waypoint_G, const AvoidParams& params) {
  AvoidDecision out;
  AvoidWorkspace work;
  DecideAvoid(probable_objects_G, waypoint_G, params, out, work);
  return out;
}

void DecideAvoid(std::span<const Eigen::Vector3d> probable_objects_G, const Eigen::Vector3d& waypoint_G,
                 const AvoidParams& params, AvoidDecision& out, AvoidWorkspace& work) {
  if (!(params.bubble_radius_m > 0) || !(params.lattice_spacing_m > 0) ||
      !(params.min_radius_m > 0)) {
    throw std::invalid_argument(
        "avoid: bubble_radius_m, lattice_spacing_m and min_radius_m must be positive");
  }
  if (!waypoint_G.allFinite() ||
      !std::all_of(probable_objects_G.begin(), probable_objects_G.end(),
                   [](const Eigen::Vector3d& o) { return o.allFinite(); })) {
    throw std::invalid_argument("avoid: the waypoint and every object must be finite");
  }
  out.kind = AvoidKind::kContinue;
  out.search_case = 0;
  FindThreats(probable_objects_G, params.bubble_radius_m, out.threats);
  out.radius_m = params.bubble_radius_m;
  if (out.threats.empty()) {  // step 19
    out.setpoint_G = waypoint_G;
    return;
  }
  const double h = params.lattice_spacing_m;
  out.kind = AvoidKind::kAvoid;
  out.search_case = 1;
  // Step 11 (case 1, eq. 7).
  if (const auto v =
          SearchAtRadius(probable_objects_G, waypoint_G, params.bubble_radius_m, h, params.floor_z_G, work)) {
    out.setpoint_G = *v;
    return;
  }
  out.search_case = 2;
  double r = params.bubble_radius_m;
  for (const Eigen::Vector3d& o : probable_objects_G)
    r = std::min(r, o.norm());  // eq. 8 (a threat is <= s)
  while (true) {
    out.radius_m = r;
    if (const auto v = SearchAtRadius(probable_objects_G, waypoint_G, r, h, params.floor_z_G, work)) {  // step 16
      out.setpoint_G = *v;
      return;
    }
    if (r <= params.min_radius_m) break;
    // The paper's "halve the size of the safety bubble in each step", down to the floor.
    r = std::max(r / 2, params.min_radius_m);
  }
  out.kind = AvoidKind::kBrake;
  out.setpoint_G = Eigen::Vector3d::Zero();
}

}  // namespace saa::avoid
