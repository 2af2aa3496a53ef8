// What one run gives back: its outcome, metrics, trajectory and files, and the
// options it is flown with.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "sim/base/run_logs.h"
#include "sim/saa/diagnostics.h"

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

struct RunOptions {
  double stop_time_s = -1;       // stop early (< 0: run to duration_s)
  std::string images_dir;        // where diagnostic images go
  ImageMode images = ImageMode::kNone;
  RunLogs* logs = nullptr;       // where trajectory/clearance/decisions.csv go as the run goes (null: none)
  std::string run_dir;           // the run's output folder, for an algorithm's own files ("" when none)
};

// 0 pass, 1 fail, 3 crash (2 is bad input, raised before a run starts); an
// interrupted run exits 128 + the signal, as a process killed by it would.
int ExitCode(Outcome o, int stop_signal = 0);
const char* OutcomeName(Outcome o);

}  // namespace saa::sim
