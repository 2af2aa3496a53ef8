// Bring your own SAA: an algorithm registered by a file of its own (the test's
// near_brake, tests/sim/loop/near_brake.h) flies the tree approach through the same
// loop as the built-in ones: its decisions take effect, its columns reach
// decisions.csv and its record metrics.json, its block is read from the scenario, and
// the built-in algorithms' keys are ignored beside it.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "sim/base/run_logs.h"
#include "sim/loop/runner.h"
#include "sim/scenario/scenario.h"
#include "tests/sim/loop/near_brake.h"
#include "tests/sim/temp_dir.h"

namespace saa::sim {
namespace {

const std::string kSrc = SAA_SOURCE_DIR;

class OwnAlgorithm : public saa::testing::TempDirTest {
 protected:
  // Flies tree_approach with near_brake for 8 s (the tree is 6 m ahead at 1.5 m/s).
  RunResult Fly(const std::vector<std::string>& extra, std::string* decisions_csv) {
    std::vector<std::string> sets = {"saa.algorithm=near_brake", "duration_s=8"};
    sets.insert(sets.end(), extra.begin(), extra.end());
    Simulation sim(LoadScenario(kSrc + "/scenarios/tree_approach.yaml", sets));
    const std::string out = (dir_ / "run").string();
    RunLogs logs(out, "--out");
    RunOptions opt;
    opt.logs = &logs;
    RunResult r = sim.Run(opt);
    WriteRunOutputs(r, &logs, out);
    std::ifstream in(out + "/decisions.csv");
    std::stringstream text;
    text << in.rdbuf();
    *decisions_csv = text.str();
    return r;
  }
};

TEST_F(OwnAlgorithm, NearBrakeStopsShortOfTheTree) {
  std::string csv;
  const RunResult r = Fly({}, &csv);
  const nlohmann::json& m = r.metrics;
  EXPECT_EQ(m["saa_algorithm"], "near_brake");
  EXPECT_FALSE(m["collided"].get<bool>());
  EXPECT_FALSE(m["goal_reached"].get<bool>());  // it holds in front of the tree
  EXPECT_GT(m["brake_commands"].get<int>(), 0);
  EXPECT_GT(m["near_brake"]["braking_frames"].get<int>(), 0);
  // It stopped within the 2 m it brakes at, and not much closer.
  EXPECT_GT(m["min_clearance_m"].get<double>(), 0.8);
  EXPECT_LT(m["min_clearance_m"].get<double>(), 2.0);
  EXPECT_NE(csv.find(",nearest_m\n"), std::string::npos) << csv.substr(0, 300);
  EXPECT_NE(csv.find(",brake,"), std::string::npos);
  // The built-in algorithms' columns are theirs: none here.
  EXPECT_EQ(csv.find("cc_removed"), std::string::npos);
}

TEST_F(OwnAlgorithm, ItsBlockIsReadAndTheOthersIgnored) {
  std::string near_csv, far_csv;
  // saa.predict is the predictive algorithm's: with near_brake chosen it is not read.
  const RunResult near = Fly({"saa.near_brake.distance_m=1.6", "saa.predict.horizon_s=0"}, &near_csv);
  const RunResult far = Fly({"saa.near_brake.distance_m=3.0"}, &far_csv);
  EXPECT_FALSE(near.metrics["collided"].get<bool>());
  EXPECT_GT(near.metrics["min_clearance_m"].get<double>(), 0.2);
  // Braking at 3 m holds the drone further from the tree than braking at 1.6 m.
  EXPECT_GT(far.metrics["min_clearance_m"].get<double>(), near.metrics["min_clearance_m"].get<double>() + 1.0);
}

}  // namespace
}  // namespace saa::sim
