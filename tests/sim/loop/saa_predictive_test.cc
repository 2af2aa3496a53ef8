// The predictive SAA (saa.algorithm: predictive) in closed loop, on short variants of the
// suite's thrown box and tree approach with their fixed seeds: no collision, the goal
// (the hover point, the waypoint past the tree) reached; the flyable evasive reference
// keeps tilt under 60 deg and the reference continuous, and consecutive avoid setpoints
// move by at most the evasion's reach unless a new threat appears.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/predict/evasion.h"
#include "sim/loop/runner.h"
#include "sim/scenario/scenario.h"

namespace saa::sim {
namespace {

const std::string kSrc = SAA_SOURCE_DIR;

struct Flight {
  RunResult result;
  std::string decisions_csv, trajectory_csv;  // the run's decisions.csv and trajectory.csv
};

Flight Fly(const std::string& scenario, std::vector<std::string> sets) {
  sets.push_back("saa.algorithm=predictive");
  Simulation sim(LoadScenario(kSrc + "/scenarios/" + scenario, sets));
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("saa_predictive_" + std::to_string(::getpid()) + "_" + scenario);
  Flight f;
  {
    RunLogs logs(dir.string(), "--out");
    RunOptions opt;
    opt.logs = &logs;
    f.result = sim.Run(opt);
    logs.Commit();
  }
  for (auto [name, text] : {std::pair{"decisions.csv", &f.decisions_csv}, {"trajectory.csv", &f.trajectory_csv}}) {
    std::ifstream in(dir / name);
    text->assign(std::istreambuf_iterator<char>(in), {});
  }
  std::filesystem::remove_all(dir);
  EXPECT_NE(f.result.outcome, Outcome::kCrash) << f.result.reason;
  return f;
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
void ExpectFlyable(const Flight& f) {
  const RunResult& r = f.result;
  EXPECT_LT(r.metrics["max_tilt_deg"].get<double>(), 60.0);
  // The reference never steps: between log samples it moves about v dt. A resume starts
  // the mission from the vehicle's position, so the tracking error (a few cm) may show.
  double worst = 0;
  const auto traj = Rows(f.trajectory_csv);
  auto vec = [](const std::map<std::string, std::string>& row, const char* x, const char* y, const char* z) {
    return Eigen::Vector3d(std::stod(row.at(x)), std::stod(row.at(y)), std::stod(row.at(z)));
  };
  for (size_t k = 1; k < traj.size(); ++k) {
    const auto &a = traj[k - 1], &b = traj[k];
    const double dt = std::stod(b.at("t")) - std::stod(a.at("t"));
    const double step = (vec(b, "ref_px", "ref_py", "ref_pz") - vec(a, "ref_px", "ref_py", "ref_pz")).norm() -
                        0.5 * (vec(a, "ref_vx", "ref_vy", "ref_vz") + vec(b, "ref_vx", "ref_vy", "ref_vz")).norm() * dt;
    worst = std::max(worst, step);
  }
  EXPECT_LT(worst, 0.15) << "the reference stepped";
  // Consecutive evasive setpoints: within the reach unless the threats grew.
  const double reach_m = predict::EvasionParams{}.max_reach_m;
  const auto rows = Rows(f.decisions_csv);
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
  const Flight f = Fly("thrown_box.yaml", {"duration_s=9"});
  const nlohmann::json& m = f.result.metrics;
  EXPECT_FALSE(m["collided"].get<bool>()) << m["collisions"].dump();
  EXPECT_FALSE(m["ground_contact"].get<bool>());
  EXPECT_GT(m["avoid_commands"].get<int>(), 0);
  // The box was tracked as a moving object.
  EXPECT_GE(m["predictive"]["max_moving_tracks"].get<int>(), 1);
  EXPECT_TRUE(m["goal_reached"].get<bool>());
  ExpectFlyable(f);
}

// The tree is kept out of the bubble. The 8 s variant ends while the drone is on its way
// round the trunk and the canopy (the evasion ranks setpoints by the way around them,
// core/predict/cost_to_go.h); the suite's 20 s flights judge the waypoint.
TEST(PredictiveSaa, KeepsTheTreeOutOfTheBubble) {
  const Flight f = Fly("tree_approach.yaml", {"duration_s=8"});
  const nlohmann::json& m = f.result.metrics;
  EXPECT_FALSE(m["collided"].get<bool>()) << m["collisions"].dump();
  EXPECT_FALSE(m["ground_contact"].get<bool>());
  EXPECT_GT(m["avoid_commands"].get<int>(), 0);
  EXPECT_GT(m["min_clearance_m"].get<double>(), 0.5);  // clear of a near miss
  ExpectFlyable(f);
}

}  // namespace
}  // namespace saa::sim
