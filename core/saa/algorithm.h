// A sense-and-avoid algorithm as the testbed flies it: a system with one input, the
// perception frame, and one output, the decision, each a value (Drake's habit: what
// flows between systems is a value, and nobody reaches into another's state). The
// simulator renders the frame, applies the decision after the scenario's latency
// (core/saa/decision_guidance.h) and scores both against ground truth; it never looks
// inside an algorithm. Algorithms are registered by name (sim/algorithms/registry.h)
// and a scenario chooses one with `saa.algorithm`.
//
// Nothing here knows the simulator: the same algorithm runs on a real drone's images.
#pragma once

#include <cmath>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "core/geometry/camera.h"
#include "core/predict/evasive_reference.h"
#include "core/predict/governor.h"

namespace saa {

struct StereoImages {
  cv::Mat1b left, right;  // rectified gray pair, one rig
};

// What the drone has at one perception frame's time stamp.
struct Frame {
  long index = 0;   // perception frames so far, dropped ones counted
  double t_s = 0;   // image time [s]
  std::span<const geometry::StereoRig> rigs;  // camera models, one per pair
  std::span<const StereoImages> pairs;        // the images, in the rigs' order
  // The loop's matcher's disparities of the pairs [px] (stereo::kInvalidDisparity where
  // none), with the scenario's matcher noise in them; empty when the loop made none
  // (an algorithm that reads no disparities: Algorithm::uses_disparities).
  std::span<const cv::Mat1f> disparities;
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();  // attitude estimate (possibly noisy)
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();      // position estimate, world [m]
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();    // velocity estimate, world [m/s]
  double altitude_m = 0;                               // height of B above the ground [m]
  predict::RefState flown;  // the reference the controller flies at t_s (p, v, a in W)
  Eigen::Vector3d waypoint_W = Eigen::Vector3d::Zero();  // the mission's current target W_n [m]
  double cruise_speed_mps = 0;  // the mission's cruise speed (0: unknown) [m/s]
};

// Continue on the mission (its speed capped where a cap is given), fly to a setpoint,
// or brake. The names are decisions.csv's.
enum class Action { kContinue, kAvoid, kBrake };
const char* ActionName(Action a);  // "continue", "avoid", "brake"

// How the guidance flies an avoid setpoint or a brake.
struct Manoeuvre {
  enum class Reference {
    // The mission's critically damped evasive reference, started from the vehicle's
    // position and velocity (core/guidance/mission.h); a brake holds position.
    kDamped,
    // An acceleration-, tilt- and jerk-limited reference restarted from the reference
    // being flown, so p, v, a stay continuous (core/predict/evasive_reference.h, with
    // `limits`); a brake flies to the decision's setpoint (its stop).
    kFlyable,
  };
  Reference reference = Reference::kDamped;
  // A setpoint within this of the one being flown is the same command [m] (the paper's
  // lattice step; 0 restarts on any change).
  double same_setpoint_m = 0;
  predict::EvasiveParams limits;  // kFlyable's limits
};

// While continuing: no faster toward each direction than the cap there.
struct SpeedCap {
  bool enabled = false;
  predict::DirectionArray v_max_mps{};  // per predict::CubeDirections() entry, W-aligned [m/s]
  double decel_mps2 = 0;                // how fast the guidance may slow down to a cap [m/s^2]
};

// Where the algorithm believes obstacles are, for the scores and the failure taxonomy
// (which read only probable_W) and the diagnostic images. An algorithm that reports
// none scores no OG precision, zero recall, and its failures are never "detected".
struct Detections {
  Eigen::Matrix3d R_WG = Eigen::Matrix3d::Identity();  // the cells' axes in W
  double cell_m = 0;                                   // cell edge [m]; 0: points
  std::vector<Eigen::Vector3d> probable_W;    // centres of what it takes for obstacles [m]
  std::vector<Eigen::Vector3d> improbable_W;  // occupied but judged noise by the temporal test [m]
  std::vector<Eigen::Vector3d> removed_W;     // occupied but judged noise by size [m]
};

// One of an algorithm's own decisions.csv columns.
struct Column {
  enum class Kind {
    kCount,  // a whole number
    kReal,   // three decimals
    kMs,     // a stage's wall time [ms]: three decimals, and its p50/p95 in metrics.json timing_ms
  };
  std::string name;
  Kind kind = Kind::kReal;
  bool label = false;  // also shown in the diagnostic images' title
};

struct Decision {
  Action action = Action::kContinue;
  Eigen::Vector3d setpoint_W = Eigen::Vector3d::Zero();  // where to fly (kAvoid; kBrake when kFlyable) [m]
  Manoeuvre manoeuvre;
  SpeedCap speed_cap;
  Detections detections;
  std::vector<double> values;  // the algorithm's columns() in order; NaN: an empty cell
};

// An algorithm's record of a whole run: metrics.json's block `name`.
struct RecordField {
  std::string name;
  double value = NAN;   // NaN: null
  bool whole = false;   // written as an integer
};
struct Record {
  std::string name;  // "" : no block
  std::vector<RecordField> fields;
};

class Algorithm {
 public:
  virtual ~Algorithm() = default;

  // One frame. The decision is the algorithm's own and may be overwritten by the next
  // Step: copy what is to be kept.
  virtual const Decision& Step(const Frame& frame) = 0;
  // A frame that was lost: no images, no decision.
  virtual void SkipFrame() {}

  // Its decisions.csv columns, the same for every frame of a run.
  virtual std::vector<Column> columns() const { return {}; }
  // Whether it reads Frame::disparities (the loop then runs its matcher every frame).
  virtual bool uses_disparities() const { return false; }
  // Its record of the run so far (metrics.json's block).
  virtual Record record() const { return {}; }
};

}  // namespace saa
