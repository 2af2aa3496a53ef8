// Safety statistics of a results folder, as aviation's detect-and-avoid
// evaluation reports them: per group of runs (scenario, configuration, SAA on or
// off) the collision and near-miss rates with Wilson intervals, clearance
// percentiles, the goal rate, and the risk ratio of the SAA against its SAA-off
// twins with Katz's interval (sim/campaign/binomial.h). Also the breakdown by drawn keys
// (`saa_sim stats DIR --by KEY[:BINS]`) and the statistical comparison `regress`
// makes between two campaigns (exact McNemar on the same draws, else Fisher).
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

namespace saa::sim {

// What the statistics read of one run's metrics.json.
struct CampaignRun {
  std::string run;       // folder name
  std::string scenario;  // scenario name
  std::string config;    // batch.config ("" without configurations)
  std::string saa;       // "on" or "off" (saa_enabled)
  bool crash = false;    // result crash: outside the rates
  bool collided = false;
  bool near_miss = false;      // collided, or min clearance under near_miss_m
  double min_clearance_m = 0;  // collisions count as 0 [m]; NaN when unknown
  bool goal_reached = false;
  bool observable = false;    // SAA on: the obstacle showed in a view before the event (sim/saa/taxonomy.h)
  std::string failure_class;  // SAA on, collision or near miss: unobservable, undetected, late or avoidance
  std::string draw;                          // seed and drawn values: equal on the same draw
  std::map<std::string, std::string> drawn;  // batch.drawn, key -> value
};

// The runs of dir with a readable metrics.json, sorted by folder name.
std::vector<CampaignRun> LoadCampaignRuns(const std::string& dir);

// The groups of runs as stats.json lists them.
nlohmann::json CampaignGroups(const std::vector<CampaignRun>& runs);

// Writes DIR/stats.json ({"groups": [...]}) and DIR/stats.csv (one row per group),
// atomically, from the runs' metrics.json (summarize calls it).
void WriteCampaignStats(const std::string& dir);

// `saa_sim stats DIR --by KEY[:BINS] ...`: each group broken down by the drawn
// keys (numbers in BINS equal-width bins, default 5; other values by value),
// printed and written to DIR/stats_by.json. A key no run drew is bad input.
struct StatsCommand {
  std::string dir;
  std::vector<std::string> by;  // KEY or KEY:BINS; KEY as drawn (encounter.speed_mps) or its last part (speed_mps)
};
int RunStatsCommand(const StatsCommand& cmd);

// Runs in groups of at least min_runs on either side, when both folders hold
// stats.json: regress lists their per-run changes as info.
std::set<std::string> CampaignGroupRuns(const std::string& baseline, const std::string& current, int min_runs = 20);

// When both folders hold stats.json: per group, a collision or near-miss count
// significantly higher than the baseline's (one-sided p < 0.05; exact McNemar
// when both sides flew the same draws, else Fisher) and clearance_p5 lower by more
// than clearance_tol_m are regressions. Prints rows as regress does, appends them
// to report["rows"] and returns the number of regressions.
int CompareCampaignStats(const std::string& baseline, const std::string& current, double clearance_tol_m,
                         nlohmann::json* report);

}  // namespace saa::sim
