// Cost-to-go around static obstacles (see cost_to_go.h).
#include "core/predict/cost_to_go.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <utility>

namespace saa::predict {
namespace {

// Squared distance from c to the segment a-b.
double SegmentDistance2(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d d = b - a;
  const double dd = d.squaredNorm();
  const double u = dd > 0 ? std::clamp((c - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (a + u * d - c).squaredNorm();
}

}  // namespace

CostToGo::CostToGo(const Eigen::Vector3d& centre_W, const Eigen::Vector3d& goal_W,
                   std::span<const Eigen::Vector3d> cells_W, const CostToGoParams& p) {
  Build(centre_W, goal_W, cells_W, p);
}

void CostToGo::Build(const Eigen::Vector3d& centre_W, const Eigen::Vector3d& goal_W,
                     std::span<const Eigen::Vector3d> cells_W, const CostToGoParams& p) {
  if (!(p.cell_m > 0 && (p.half_extent_m.array() > 0).all() && p.clearance_m >= 0 &&
        std::isfinite(p.cell_m) && p.half_extent_m.allFinite() && std::isfinite(p.clearance_m))) {
    throw std::invalid_argument("CostToGoParams: positive cell and extents, clearance >= 0");
  }
  params_ = p;
  goal_W_ = goal_W;
  cells_W_.assign(cells_W.begin(), cells_W.end());
  const double h = p.cell_m;
  const Eigen::Vector3i half = (p.half_extent_m / h + Eigen::Vector3d::Constant(1e-9))
                                   .array()
                                   .floor()
                                   .cast<int>()
                                   .max(1);
  dims_ = 2 * half + Eigen::Vector3i::Ones();
  const Eigen::Vector3d snapped = (centre_W / h).array().round() * h;
  origin_ = snapped - h * half.cast<double>();
  const int n = dims_.prod();
  penalty_m_ = n * h * std::sqrt(3.0);  // longer than any path through the lattice
  blocked_.assign(n, 0);
  dist_.assign(n, std::numeric_limits<double>::infinity());
  BlockNodes();
  open_.clear();
  SeedAroundGoal();
  if (open_.empty()) SeedExitFaces();
  Propagate();
}

void CostToGo::BlockNodes() {
  const double h = params_.cell_m;
  for (int k = 0; k < dims_.z(); ++k) {
    if (NodePosition({0, 0, k}).z() >= params_.floor_z_W) continue;
    for (int j = 0; j < dims_.y(); ++j) {
      for (int i = 0; i < dims_.x(); ++i) blocked_[Index({i, j, k})] = 1;
    }
  }
  const double r = params_.clearance_m, r2 = r * r;
  for (const Eigen::Vector3d& c : cells_W_) {
    const Eigen::Vector3d lo = (c - origin_ - Eigen::Vector3d::Constant(r)) / h;
    const Eigen::Vector3d hi = (c - origin_ + Eigen::Vector3d::Constant(r)) / h;
    const Eigen::Vector3i a = lo.array().ceil().cast<int>().max(0);
    const Eigen::Vector3i b = hi.array().floor().cast<int>().min(dims_.array() - 1);
    for (int k = a.z(); k <= b.z(); ++k) {
      for (int j = a.y(); j <= b.y(); ++j) {
        for (int i = a.x(); i <= b.x(); ++i) {
          if ((NodePosition({i, j, k}) - c).squaredNorm() < r2) blocked_[Index({i, j, k})] = 1;
        }
      }
    }
  }
}

void CostToGo::Push(double d, int id) {
  open_.push_back({d, id});
  std::push_heap(open_.begin(), open_.end(), std::greater<std::pair<double, int>>());
}

void CostToGo::Seed(const Eigen::Vector3i& ijk) {
  const int id = Index(ijk);
  if (blocked_[id]) return;
  const double d = (NodePosition(ijk) - goal_W_).norm();
  if (d < dist_[id]) {
    dist_[id] = d;
    Push(d, id);
  }
}

void CostToGo::SeedAroundGoal() {
  const Eigen::Vector3d g = (goal_W_ - origin_) / params_.cell_m;
  const bool goal_inside = (g.array() >= -0.5).all() && (g.array() <= dims_.cast<double>().array() - 0.5).all();
  if (!goal_inside) return;
  const Eigen::Vector3i c = g.array().round().cast<int>();
  for (int dk = -1; dk <= 1; ++dk) {
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const Eigen::Vector3i ijk = c + Eigen::Vector3i(di, dj, dk);
        if (Inside(ijk)) Seed(ijk);
      }
    }
  }
}

void CostToGo::SeedExitFaces() {
  // The faces whose outward normal has the goal ahead: a straight line leaving a box
  // through a face it heads out of never comes back in.
  for (int k = 0; k < dims_.z(); ++k) {
    for (int j = 0; j < dims_.y(); ++j) {
      for (int i = 0; i < dims_.x(); ++i) {
        const Eigen::Vector3i ijk(i, j, k);
        const Eigen::Vector3d x = NodePosition(ijk);
        bool exit = false;
        for (int a = 0; a < 3 && !exit; ++a) {
          if (ijk(a) == 0 && goal_W_(a) < x(a)) exit = true;
          if (ijk(a) == dims_(a) - 1 && goal_W_(a) > x(a)) exit = true;
        }
        if (exit) Seed(ijk);
      }
    }
  }
}

void CostToGo::Propagate() {
  const double h = params_.cell_m;
  std::array<std::pair<Eigen::Vector3i, double>, 26> steps;
  int num_steps = 0;
  for (int dk = -1; dk <= 1; ++dk) {
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if (di || dj || dk) {
          steps[num_steps++] = {Eigen::Vector3i(di, dj, dk), h * std::sqrt(double(di * di + dj * dj + dk * dk))};
        }
      }
    }
  }
  using Entry = std::pair<double, int>;
  std::vector<Entry>& open = open_;
  while (!open.empty()) {
    std::pop_heap(open.begin(), open.end(), std::greater<Entry>());
    const auto [d, id] = open.back();
    open.pop_back();
    if (d > dist_[id]) continue;
    const Eigen::Vector3i ijk(id % dims_.x(), (id / dims_.x()) % dims_.y(), id / (dims_.x() * dims_.y()));
    for (const auto& [off, len] : steps) {
      const Eigen::Vector3i nb = ijk + off;
      if (!Inside(nb)) continue;
      const int nid = Index(nb);
      if (blocked_[nid] || d + len >= dist_[nid]) continue;
      dist_[nid] = d + len;
      Push(dist_[nid], nid);
    }
  }
}

bool CostToGo::LineOfSight(const Eigen::Vector3d& x) const {
  const double r2 = params_.clearance_m * params_.clearance_m;
  for (const Eigen::Vector3d& c : cells_W_) {
    if (SegmentDistance2(x, goal_W_, c) < r2) return false;
  }
  return true;
}

double CostToGo::Node(const Eigen::Vector3i& ijk) const {
  return Inside(ijk) ? dist_[Index(ijk)] : std::numeric_limits<double>::infinity();
}

bool CostToGo::Blocked(const Eigen::Vector3i& ijk) const { return Inside(ijk) && blocked_[Index(ijk)]; }

double CostToGo::At(const Eigen::Vector3d& x) const {
  const double straight = (x - goal_W_).norm();
  if (LineOfSight(x)) return straight;
  const Eigen::Vector3i c = ((x - origin_) / params_.cell_m).array().round().cast<int>();
  double best = std::numeric_limits<double>::infinity();
  for (int dk = -1; dk <= 1; ++dk) {
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const Eigen::Vector3i ijk = c + Eigen::Vector3i(di, dj, dk);
        const double d = Node(ijk);
        if (std::isfinite(d)) best = std::min(best, d + (NodePosition(ijk) - x).norm());
      }
    }
  }
  return std::isfinite(best) ? best : straight + penalty_m_;
}

}  // namespace saa::predict
