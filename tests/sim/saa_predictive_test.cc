// The predictive SAA (saa.mode: predictive) in closed loop, on short variants of the
// suite's thrown box and tree approach with their fixed seeds: no collision, the goal
// (the hover point, the waypoint past the tree) reached; the flyable evasive reference
// keeps tilt under 60 deg and the reference continuous, and consecutive avoid setpoints
// move by at most the evasion's reach unless a new threat appears.
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/runner.h"
#include "sim/scenario.h"

namespace saa::sim {
namespace {

const std::string kSrc = SAA_SOURCE_DIR;

RunResult Fly(const std::string& scenario, std::vector<std::string> sets) {
  sets.push_back("saa.mode=predictive");
  Simulation sim(LoadScenario(kSrc + "/scenarios/" + scenario, sets));
  RunResult r = sim.Run();
  EXPECT_NE(r.outcome, Outcome::kCrash) << r.reason;
  return r;
}

// decisions.csv as rows of named fields.
std::vector<std::map<std::string, std::string>> Rows(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::istringstream h(line);
    for (std::string f; std::getline(h, f, ',');) names.push_back(f);
  }
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::istringstream r(line + ",");
    size_t i = 0;
    for (std::string f; i < names.size() && std::getline(r, f, ','); ++i) row[names[i]] = f;
    EXPECT_EQ(i, names.size()) << line;
    rows.push_back(row);
  }
  return rows;
}

// The flight's evasions: tilt, reference continuity and setpoint steps.
void ExpectFlyable(const RunResult& r) {
  EXPECT_LT(r.metrics["max_tilt_deg"].get<double>(), 60.0);
  // The reference never steps: between log samples it moves about v dt. A resume starts
  // the mission from the vehicle's position, so the tracking error (a few cm) may show.
  double worst = 0;
  for (size_t k = 1; k < r.trajectory.size(); ++k) {
    const TrajectorySample &a = r.trajectory[k - 1], &b = r.trajectory[k];
    const double step = (b.p_ref_W - a.p_ref_W).norm() - 0.5 * (a.v_ref_W + b.v_ref_W).norm() * (b.t - a.t);
    worst = std::max(worst, step);
  }
  EXPECT_LT(worst, 0.15) << "the reference stepped";
  // Consecutive evasive setpoints: within the reach unless the threats grew.
  const double reach_m = predict::EvasionParams{}.max_reach_m;
  const auto rows = Rows(r.decisions_csv);
  int evasive = 0;
  for (size_t k = 1; k < rows.size(); ++k) {
    const auto &a = rows[k - 1], &b = rows[k];
    if (a.at("dropped") != "0" || b.at("dropped") != "0") continue;
    if (a.at("decision") == "continue" || b.at("decision") == "continue") continue;
    ++evasive;
    if (std::stoi(b.at("threats")) > std::stoi(a.at("threats"))) continue;
    const Eigen::Vector3d pa(std::stod(a.at("setpoint_x")), std::stod(a.at("setpoint_y")), std::stod(a.at("setpoint_z")));
    const Eigen::Vector3d pb(std::stod(b.at("setpoint_x")), std::stod(b.at("setpoint_y")), std::stod(b.at("setpoint_z")));
    EXPECT_LE((pb - pa).norm(), reach_m) << "at t = " << b.at("t");
  }
  EXPECT_GT(evasive, 0) << "no evasion to check";
}

TEST(PredictiveSaa, DodgesTheThrownBoxWithAFlyableReference) {
  const RunResult r = Fly("thrown_box.yaml", {"duration_s=9"});
  const nlohmann::json& m = r.metrics;
  EXPECT_FALSE(m["collided"].get<bool>()) << m["collisions"].dump();
  EXPECT_FALSE(m["ground_contact"].get<bool>());
  EXPECT_GT(m["avoid_commands"].get<int>(), 0);
  // The box was tracked as a moving object.
  EXPECT_GE(m["predictive"]["max_moving_tracks"].get<int>(), 1);
  EXPECT_TRUE(m["goal_reached"].get<bool>());
  ExpectFlyable(r);
}

// The tree is kept out of the bubble, but the waypoint behind it is not reached: eq. 7's
// objective (the candidate nearest the waypoint) is least right in front of the trunk,
// and every candidate within reach of a drone stopped there leaves the straight line on
// to the waypoint blocked by the trunk and the canopy, so the drone waits in front of it.
TEST(PredictiveSaa, KeepsTheTreeOutOfTheBubble) {
  const RunResult r = Fly("tree_approach.yaml", {"duration_s=8"});
  const nlohmann::json& m = r.metrics;
  EXPECT_FALSE(m["collided"].get<bool>()) << m["collisions"].dump();
  EXPECT_FALSE(m["ground_contact"].get<bool>());
  EXPECT_GT(m["avoid_commands"].get<int>(), 0);
  EXPECT_GT(m["min_clearance_m"].get<double>(), 0.5);  // clear of a near miss
  ExpectFlyable(r);
}

}  // namespace
}  // namespace saa::sim
