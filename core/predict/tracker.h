// Multi-object tracker for the predictive SAA: the objects of each frame (objects.h,
// from the SAA paper's probable ROI cells: Godaliyadda, Kwon, Moore, Cheng, "A Sense and Avoid
// Algorithm using Surround Stereo Vision for Drones", Algorithm 1 step 9) are tracked in
// the world frame W by one constant-velocity Kalman filter each (kalman.h).
//
// Association: global nearest neighbour with a chi-square gate on the innovation
// (Bar-Shalom, Li, Kirubarajan, "Estimation with Applications to Tracking and
// Navigation", its validation gate nu' S^-1 nu <= gamma, gamma = 11.34 for 3 dof at 99 %),
// solved greedily by increasing cost, which at tens of objects is enough. An object that
// fails the gate may still join a large track whose cells it touches: the centroid of a
// partly seen wall jumps as the view changes, its cells do not.
//
// Life cycle (an M-of-N track confirmation logic):
//   tentative -> confirmed after `confirm_hits` hits in the last `confirm_window` frames
//   (deleted once that can no longer happen); confirmed -> coasting when unmatched;
//   coasting -> confirmed when matched again; coasting tracks keep their cells, moved
//   forward at the track's velocity, and are deleted `coast_s` after their last hit, or
//   after `unseen_in_view_frames` frames in which their predicted position was inside a
//   camera's view and range and nothing matched.
//
// Static or moving: a track is static (reported v = 0) if its extent ever exceeded
// `static_extent_m` (an object does not shrink, its visible part does), or its speed is
// not significant, |v| < max(v_min, k sigma_v) with sigma_v = sqrt(trace P_vv), the RMS
// error of the velocity vector (a sigma along v alone would let an isotropic error on
// a zero velocity pass k = 2 in 26 % of frames; the RMS, in under 1 %), in
// `moving_frames` consecutive frames. The centroid of a partly seen wall or trunk drifts as the
// view changes; that drift must not become a velocity.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <span>
#include <vector>

#include "core/predict/kalman.h"
#include "core/predict/objects.h"

namespace saa::predict {

struct TrackerParams {
  double sigma_a_mps2 = 4.0;      // white acceleration: a thrown box feels gravity and drag only
  double sigma_v0_mps = 6.0;      // a new track's velocity sigma: the fastest throws of interest
  double gate_chi2 = 11.34;       // chi-square, 3 dof, 99 %
  int confirm_hits = 2;           // M of N: 2 hits ...
  int confirm_window = 3;         // ... in 3 frames, one frame more than the temporal filter's
  double coast_s = 0.5;           // kept this long after the last hit: a box crossing a view edge
  int unseen_in_view_frames = 3;  // deleted after this many in-view frames without a match
  double static_extent_m = 1.5;   // larger objects (walls, canopies) are static
  double static_speed_mps = 0.5;  // v_min: slower than this is centroid drift, not motion
  double static_speed_sigmas = 2.0;  // k: a speed within 2 sigma of 0 is not significant
  // A track turns moving only after its speed was significant in this many consecutive
  // frames: one unlucky estimate (the test's 1 % tail) must not send a tree flying.
  int moving_frames = 2;
  // Cells within this many cell sides count as touching for the large-track fallback.
  double touch_cells = 1.0;
  // Measurement model: sigma_z = max(D_grid / sqrt(12), Z^2 sigma_d / (f b)) (kalman.h).
  double cell_m = 0.5;       // D_grid, the paper's 50 cm ROI cells
  double focal_px = 160.0;   // f of the M100's 73.74 deg, 240-row cameras
  double baseline_m = 0.15;  // b of the M100's pairs
  double sigma_d_px = 0.25;  // sub-pixel disparity error of the parabola refinement
};

enum class TrackState { kTentative, kConfirmed, kCoasting };

struct Track {
  int id = 0;  // unique, increasing in birth order
  TrackState state = TrackState::kTentative;
  bool is_static = true;
  bool ever_large = false;     // extent once exceeded static_extent_m
  int significant_frames = 0;  // consecutive frames with a significant speed
  ConstantVelocityKalman kf;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // filtered centroid, W [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // reported velocity, 0 when static, W [m/s]
  double extent_m = 0;                            // rho of the last matched object [m]
  std::vector<Eigen::Vector3d> cells_W;  // last seen cells, moved forward while coasting [m]
  Eigen::Vector3d nearest_W =
      Eigen::Vector3d::Zero();  // last seen nearest cell, moved likewise [m]
  unsigned hit_bits = 1;        // bit 0 this frame, bit 1 the one before, ...
  int age_frames = 0;           // frames since birth
  int unseen_in_view = 0;       // in-view frames without a match since the last hit
  double last_hit_s = 0;        // time of the last match [s]
  int object = -1;              // index of this frame's matched object, -1 if none
};

// True when some camera sees world point p_W [m] now (Coverage::SeesPoint_W, bound to the pose).
using SeesWorldPoint = std::function<bool(const Eigen::Vector3d& p_W)>;

class Tracker {
 public:
  explicit Tracker(const TrackerParams& params = {});  // throws std::invalid_argument on bad params

  // One frame at time t_s (non-decreasing) with its objects (in W), the drone's position
  // p_d_W [m] (the rays' origin for the measurement noise) and the coverage now.
  void Step(double t_s, std::span<const Object> objects, const Eigen::Vector3d& p_d_W,
            const SeesWorldPoint& sees);

  const std::vector<Track>& tracks() const { return tracks_; }
  const TrackerParams& params() const { return params_; }
  // Id of the track this frame's object i joined or started, by object index.
  const std::vector<int>& object_track_ids() const { return object_track_ids_; }

 private:
  void Classify(Track& t) const;
  void AssignCells(Track& t, const Object& o);  // t's cells = o's
  double MinCellDistance(const Track& t, const Object& o) const;
  // Step's stages, in order.
  void Predict(double dt);  // time update: filters, and cells at the reported velocity
  void MeasurementNoise(std::span<const Object> objects, const Eigen::Vector3d& p_d_W);  // R_
  // pairs_: inside the gate (cost = the squared Mahalanobis distance), or, for a large
  // track or object, touching cells (cost past every gated pair).
  void GatePairs(std::span<const Object> objects);
  void Associate(size_t num_objects);  // track_of_, track_used_: greedy by increasing cost
  // Measurement update of matched tracks; life cycle of the others.
  void UpdateTracks(double t_s, std::span<const Object> objects, const SeesWorldPoint& sees);
  // kept_, new_index_: a tentative track that can no longer reach M hits in its first N
  // frames is dropped, as is a coasting track past its coast time or seen-but-missed too often.
  void DeleteTracks(double t_s);
  // object_track_ids_, and a new track in kept_ for each object no kept track matched.
  void BirthTracks(double t_s, std::span<const Object> objects);

  // A gated pair of track k and object i, by cost.
  struct Pair {
    double cost;
    int track, object;
  };

  TrackerParams params_;
  std::vector<Track> tracks_;
  std::vector<int> object_track_ids_;
  // Step's buffers, kept between frames: a frame allocates nothing once they have met
  // its track and object counts. Deleted tracks wait in spare_ to be reborn with their
  // cell lists' storage.
  std::vector<Eigen::Matrix3d> R_;
  std::vector<Pair> pairs_;
  std::vector<int> track_of_, new_index_;
  std::vector<char> track_used_;
  std::vector<Track> kept_, spare_;
  size_t max_cells_ = 0;  // the most cells a track has had: cell lists reserve it
  int next_id_ = 0;
  double last_t_s_ = 0;
  bool started_ = false;
};

}  // namespace saa::predict
