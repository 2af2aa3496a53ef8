// Near-miss and perception metrics of a closed-loop run, and
// the logs behind them: clearance.csv and decisions.csv.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/world/ground_truth.h"
#include "sim/saa/perception.h"
#include "sim/base/run_logs.h"

namespace saa::sim {

class SaaMetrics {
 public:
  // clearance, decisions: where the rows of clearance.csv and decisions.csv go;
  // predictive: the predictive SAA flies (decisions.csv gets its columns, metrics.json its block).
  SaaMetrics(double near_miss_m, double bubble_radius_m, CsvLog* clearance, CsvLog* decisions,
             bool predictive = false);

  // One control step of ground truth: obstacle clearance, and the distance from the
  // CoM to the nearest obstacle surface (inside the bubble when < s). dt is the step.
  void AddClearance(double t, double dt, const Clearance& c, double com_distance_m, const std::string& nearest,
                    bool log_row);
  // One perception frame and what became of its decision.
  void AddFrame(const PerceptionFrame& f);
  void AddCommand(double t, avoid::AvoidKind kind);  // a decision that took effect

  // Adds the metrics to j (timings under "timing_ms": p50/p95 per stage).
  void Write(nlohmann::json& j, bool saa_enabled) const;

 private:
  std::string AddPredictive(const predict::PredictiveDecision& p);  // records it; returns its row columns

  double near_miss_m_, bubble_m_;
  CsvLog *clearance_csv_, *decisions_csv_;
  double min_clearance_ = INFINITY, min_ground_ = INFINITY;
  int near_miss_count_ = 0;
  bool in_near_miss_ = false;
  double near_miss_time_ = 0, bubble_time_ = 0;
  int avoid_commands_ = 0, brake_commands_ = 0, frames_ = 0, dropped_ = 0;
  double first_avoid_ = -1;
  long probable_cells_ = 0, probable_matched_ = 0, truth_cells_ = 0, truth_matched_ = 0;
  long noise_cells_ = 0, noise_rejected_ = 0;
  double bad1_sum_ = 0, density_sum_ = 0;
  int scored_ = 0, scored_frames_ = 0;  // stereo scores (pairs), scored frames
  std::vector<double> census_, match_, og_, cc_, temporal_, avoid_, render_;  // [ms] per frame
  // The predictive mode's record: most tracks (moving ones) in a frame, frames with a
  // threat and with no feasible evasion, the smallest t* and predicted miss of a threat,
  // the largest speed-aware bubble of one.
  bool predictive_ = false;
  int max_tracks_ = 0, max_moving_ = 0, threat_frames_ = 0, infeasible_frames_ = 0;
  double min_t_cpa_ = INFINITY, min_miss_ = INFINITY, max_bubble_eff_ = 0;
};

}  // namespace saa::sim
