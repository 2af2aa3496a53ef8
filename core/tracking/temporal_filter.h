// The probabilistic temporal filter of Godaliyadda et al., "A Sense and Avoid Algorithm using Surround Stereo Vision for Drones" ("Filtering Noise in Instantaneous 3D
// OG Map using Temporal Information", eqs. 3-6; Algorithm 1 steps 3-9, 20-21).
// Objects are points in the grid frame G [m] (the centres
// of the occupied ROI cells that survived the CC filter).
//
// Per frame n, with sigma = sigma_n from the frames before n:
//  - d_i = distance from O_i,n to the nearest object of frame n-1, probable or not
//    (Algorithm 1 step 4); +inf when frame n-1 has no objects.
//  - p_i = P(|delta| >= d_i) = erfc(d_i / (sigma sqrt 2)), delta ~ N(0, sigma^2) (eq. 3).
//  - O_i,n is probable iff p_i >= T (eq. 4). With no objects at n-1, p_i = 0: improbable.
//  - d_n^max = max_i d_i (eq. 5), over finite d_i; a frame has none when it has no
//    objects or frame n-1 had none.
//  - sigma_{n+1} = mean over the last L frame slots that have a d^max of
//    max(d^max, D_grid) (eq. 6); D_grid when no slot has one (the start).
//
// Frames (documented choices where the paper is silent):
//  - Update() with an empty object list is a processed frame: it becomes frame n-1
//    for the next call (so the next frame's objects are all improbable) and takes a
//    slot in the L-frame window with no d^max.
//  - SkipFrame() is a dropped frame (no images): it takes a slot in the L-frame window
//    with no d^max, and frame n-1 stays the last processed frame.
//  So the window is the last L frame periods, and slots without a d^max are left out
//  of the average (it divides by the slots that have one, not by L).
#pragma once

#include <optional>
#include <span>
#include <vector>

#include <Eigen/Geometry>

namespace saa::tracking {

struct TemporalParams {
  double grid_cell_m = 0.5;  // D_grid: eq. 6's floor and the initial sigma; the paper's 50 cm
  double probability_threshold = 0.01;  // T in eq. 4: the paper's 0.01
  int history_frames = 5;               // L in eq. 6
  // Robust option (a): eq. 5 takes this quantile of the d_i instead of their max, so
  // one noise object far from everything cannot inflate sigma. Nearest rank: the
  // smallest d_i with at least quantile * N of the d_i <= it (1.0 gives the max).
  bool use_quantile = false;  // off: eq. 5 as written
  double quantile = 0.9;      // ignores the largest 10% of displacements
  // Robust option (b): frame n-1's objects are moved by the caller's rigid transform
  // X_GnGp (frame n-1's G to frame n's G) before matching, so the drone's own motion
  // is not counted as object displacement.
  bool ego_motion_compensation = false;  // off: the paper matches the raw overlaid OGs
};

// Verdicts for one frame's objects, in the order they were given.
struct TemporalFrame {
  std::vector<double> displacement_m;  // d_i [m]; +inf when frame n-1 has no objects
  std::vector<double> probability;     // p_i (eq. 3)
  std::vector<bool> probable;          // p_i >= T (eq. 4)
  // The probable objects only, in order: Algorithm 1 step 9's O~_n [m].
  std::vector<Eigen::Vector3d> probable_objects_G;
  double sigma_m = 0;             // sigma used for this frame (eq. 6 over earlier frames) [m]
  std::optional<double> d_max_m;  // d_n^max (eq. 5, or the quantile option) [m]
};

// Carries frame n-1's objects and the d^max window between frames.
class TemporalFilter {
 public:
  // Throws std::invalid_argument unless grid_cell_m > 0, 0 < T <= 1,
  // history_frames >= 1 and 0 < quantile <= 1.
  explicit TemporalFilter(const TemporalParams& params = {});

  // Processes frame n's objects [m, frame n's G]. X_GnGp maps frame n-1's G to frame
  // n's G (the last processed frame's, if frames were skipped); it is used only with
  // ego_motion_compensation. Throws std::invalid_argument if an object (or, when used,
  // the transform) is not finite.
  TemporalFrame Update(std::span<const Eigen::Vector3d> objects_G,
                       const Eigen::Isometry3d& X_GnGp = Eigen::Isometry3d::Identity());
  // The same into out, whose vectors keep their storage: with the filter's own buffers
  // kept too, a frame allocates nothing once they have met its object count.
  void Update(std::span<const Eigen::Vector3d> objects_G, const Eigen::Isometry3d& X_GnGp,
              TemporalFrame& out);

  // A dropped frame: see the file comment.
  void SkipFrame();

  const TemporalParams& params() const { return params_; }
  // Frame n-1's objects, all of them, in frame n-1's G [m].
  const std::vector<Eigen::Vector3d>& previous_objects_G() const { return previous_objects_G_; }
  // d^max of the last L frame slots, oldest first; empty optionals for slots without one.
  const std::vector<std::optional<double>>& d_max_history() const { return d_max_history_; }
  // sigma the next Update() will use [m].
  double sigma_m() const { return sigma_m_; }

 private:
  void PushSlot(std::optional<double> d_max_m);

  TemporalParams params_;
  std::vector<Eigen::Vector3d> previous_objects_G_;
  std::vector<std::optional<double>> d_max_history_;  // at most L + 1 slots, storage kept
  double sigma_m_;
  // The nearest-neighbour index over frame n-1's objects, rebuilt each frame in these.
  struct NearestBuffers {
    std::vector<int> start, order, bucket_of, fill;
  } nearest_;
  std::vector<double> quantile_scratch_;  // the d_i for the quantile option
};

}  // namespace saa::tracking
