// A run's draws come from one place (sim/scenario/draws.h): one generator seeded by
// DrawSeed(run seed), in one order (vary in file order, then the encounter's, then the
// perturbation's keys), and a single `saa_sim run` of a file with drawn keys flies
// exactly what its batch's first repeat flies.
#include "sim/scenario/draws.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sim/scenario/scenario.h"
#include "tests/sim/saa_sim_cli.h"
#include "tests/sim/temp_dir.h"

namespace saa::sim {
namespace {

namespace fs = std::filesystem;
const std::string kSrc = SAA_SOURCE_DIR;

// A hover with a throw drawn from ranges, a vary: of the start height and a drawn wind.
std::string Drawn() {
  return "name: drawn\nworld: " + kSrc + "/models/worlds/throw.xml\nvehicle: " + kSrc +
         "/models/m100.yaml\nstart: {position: [0, 0, 2]}\nmission: {waypoints: [[0, 0, 2]]}\n"
         "duration_s: 4\nseed: 31\n"
         "vary:\n  - {key: start.position, choices: [[0, 0, 2], [0, 0, 2.5]]}\n"
         "  - {key: mission.goal_tolerance_m, range: [0.2, 0.4]}\n"
         "encounter: {kind: throw, object: box, bearing_deg: [-90, 90], speed_mps: [2, 4], miss_m: 0,\n"
         "            range_m: [4, 6], t_cpa_s: 3}\n"
         "perturb: {wind: {speed_mps: [0, 2], toward_deg: {choices: [0, 90]}}}\n"
         "pass: {no_collision: false, reach_goal: false}\n";
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Draws : public saa::testing::TempDirTest {
 protected:
  std::string File(const std::string& body) {
    const std::string path = (dir_ / "drawn.yaml").string();
    std::ofstream(path) << body;
    return path;
  }
};

TEST_F(Draws, OneGeneratorInOneOrder) {
  const Scenario sc = LoadScenario(File(Drawn()));
  const std::vector<std::string> d = saa::sim::Draws(sc, 31);
  const std::vector<std::string> keys = {"start.position",        "mission.goal_tolerance_m",
                                         "encounter.bearing_deg", "encounter.range_m",
                                         "encounter.speed_mps",   "perturb.wind.speed_mps",
                                         "perturb.wind.toward_deg"};
  ASSERT_EQ(d.size(), keys.size());
  for (size_t i = 0; i < keys.size(); ++i) EXPECT_EQ(d[i].substr(0, d[i].find('=')), keys[i]) << d[i];
  EXPECT_EQ(saa::sim::Draws(sc, 31), d);  // the same seed draws the same
  EXPECT_NE(saa::sim::Draws(sc, 32), d);
  EXPECT_EQ(DrawSeed(31), 31 * 0x9E3779B97F4A7C15ULL + 0x5AA);
  EXPECT_TRUE(HasDraws(sc));
}

TEST_F(Draws, ResolvedNothingIsLeftToDrawAndAnAssignmentFixesAVariedKey) {
  const std::string path = File(Drawn());
  const Scenario sc = LoadScenario(path);
  const Scenario r = Resolve(sc);
  EXPECT_FALSE(HasDraws(r));
  EXPECT_EQ(r.drawn, saa::sim::Draws(sc, sc.seed));
  // --set of a varied key fixes it: it is not drawn (and the others still are).
  const Scenario fixed = LoadScenario(path, {"mission.goal_tolerance_m=0.25"});
  for (const std::string& d : saa::sim::Draws(fixed, 31)) EXPECT_EQ(d.rfind("mission.goal_tolerance_m=", 0), std::string::npos);
  EXPECT_DOUBLE_EQ(Resolve(fixed).mission.goal_tolerance_m, 0.25);
  // Nothing drawn: the scenario as loaded.
  const Scenario plain = LoadScenario(kSrc + "/scenarios/hover.yaml");
  EXPECT_FALSE(HasDraws(plain));
  EXPECT_TRUE(Resolve(plain).drawn.empty());
}

// vary:, the encounter's ranges and the wind's, all in one file: `saa_sim run` flies
// the batch's first repeat (same trajectory.csv), and says what it drew.
TEST_F(Draws, ASingleRunFliesTheBatchsFirstRepeat) {
  const std::string path = File(Drawn());
  const fs::path batch = dir_ / "batch", run = dir_ / "run";
  auto [bc, bt] = saa::testing::RunSaaSim("batch " + path + " --repeat 1 -j 1 --images none --out " + batch.string());
  ASSERT_EQ(bc, 0) << bt;
  auto [rc, rt] = saa::testing::RunSaaSim("run " + path + " --images none --quiet --out " + run.string());
  ASSERT_EQ(rc, 0) << rt;
  const std::string traj = Slurp(run / "trajectory.csv");
  EXPECT_GT(traj.size(), 1000u);
  EXPECT_EQ(Slurp(batch / "drawn" / "trajectory.csv"), traj);
  const nlohmann::json b = nlohmann::json::parse(Slurp(batch / "drawn" / "metrics.json"));
  const nlohmann::json r = nlohmann::json::parse(Slurp(run / "metrics.json"));
  EXPECT_EQ(r["drawn"], b["batch"]["drawn"]);
  EXPECT_EQ(r["encounter"], b["encounter"]);
  EXPECT_EQ(r["perturb"], b["perturb"]);
}

}  // namespace
}  // namespace saa::sim
