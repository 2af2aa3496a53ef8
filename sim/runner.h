// The closed loop of one scenario: MuJoCo physics at physics_hz, rotor lag every
// physics step, guidance + Lee controller + mixer at control_hz, and ground-truth
// bookkeeping (contacts, tracking error) for the metrics.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/guidance/waypoint_reference.h"
#include "sim/events.h"
#include "sim/exploration.h"
#include "sim/ground_truth.h"
#include "sim/run_logs.h"
#include "sim/scenario.h"
#include "sim/world.h"

namespace saa::sim {

// One row of trajectory.csv.
struct TrajectorySample {
  double t = 0;                   // sim time [s]
  Eigen::Vector3d p_W, v_W;       // CoM position [m] and velocity [m/s], world
  Eigen::Quaterniond q_WB;        // attitude
  Eigen::Vector3d w_B;            // body rates [rad/s]
  Eigen::Vector3d p_ref_W, v_ref_W;  // reference [m], [m/s]
  double yaw_ref = 0;             // [rad]
  Eigen::VectorXd thrust_N;       // actual rotor thrusts, config order [N], (N rotors)
};

struct ContactEvent {
  double t = 0;            // onset time [s]
  std::string vehicle_geom, other_geom;
};

// kInterrupted: stopped by SIGTERM or SIGINT before its end; not a result.
enum class Outcome { kPass, kFail, kCrash, kInterrupted };

struct RunResult {
  Outcome outcome = Outcome::kPass;
  std::string reason;                       // why it failed or crashed ("" on pass)
  nlohmann::json metrics;                   // metrics.json
  std::vector<TrajectorySample> trajectory; // at log_hz; empty when the logs were streamed to a folder
  nlohmann::json obstacles;                 // obstacles.json: the world's collision geoms
  std::vector<std::pair<std::string, std::string>> files;  // further outputs (name, bytes): exploration's maps
};

// Diagnostic images: none, at frames whose decision is not "continue", or every frame.
enum class ImageMode { kNone, kEvents, kEvery };

struct RunOptions {
  double stop_time_s = -1;       // stop early (< 0: run to duration_s)
  std::string images_dir;        // where diagnostic images go
  ImageMode images = ImageMode::kNone;
  RunLogs* logs = nullptr;       // where trajectory/clearance/decisions.csv go as the run goes (null: none)
};

// 0 pass, 1 fail, 3 crash (2 is bad input, raised before a run starts); an
// interrupted run exits 128 + the signal, as a process killed by it would.
int ExitCode(Outcome o, int stop_signal = 0);
const char* OutcomeName(Outcome o);

class Simulation {
 public:
  // Compiles the model and binds the vehicle; throws InputError on bad input.
  explicit Simulation(const Scenario& scenario);
  // Flies from the start to duration_s, or stops early at stop_time_s (< 0: never),
  // leaving the state at that time in data() (for `saa_sim render`).
  RunResult Run(double stop_time_s = -1);
  RunResult Run(const RunOptions& options);

  const mjModel* model() const { return model_.get(); }
  mjData* data() { return data_.get(); }
  const Vehicle& vehicle() const { return vehicle_; }

 private:
  void ResetState();

  Scenario scenario_;
  ModelPtr model_;
  DataPtr data_;
  Vehicle vehicle_;
  std::vector<BoundEvent> events_;
  std::unique_ptr<GroundTruth> ground_truth_;  // clearance for the metrics
  std::unique_ptr<ExplorationTruth> exploration_truth_;  // exploration mode's bound camera and ground truth
};

// Commits the streamed logs, then writes DIR's other outputs and metrics.json last
// (each atomically), so a folder with metrics.json is complete.
void WriteRunOutputs(const RunResult& result, RunLogs* logs, const std::string& dir);

}  // namespace saa::sim
