// Exploration in closed loop (Koushan et al., "Autonomous Navigation and Mapping with a UAV" with the SAA as guard) on the short variant
// of scenarios/explore_city.yaml: the first 30 s of the same flight, fixed seed.
// It must not collide, must map a share of the town set from measurement, and must
// leave a map.bt that OctoMap reads back.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "sim/loop/runner.h"
#include "sim/scenario/scenario.h"
#include "tests/sim/temp_dir.h"

namespace saa::sim {
namespace {

const std::string kSrc = SAA_SOURCE_DIR;
const std::vector<std::string> kShort = {"duration_s=30"};
// Measured 0.47 mapped at 30 s (seed 23; the run is deterministic); the bound leaves
// room for small planning changes but fails if the explorer stalls or wanders.
constexpr double kMinExplored = 0.35;

class ExploreShort : public saa::testing::TempDirTest {};

TEST_F(ExploreShort, MapsTheTownWithoutCollisionAndWritesAMapOctoMapReads) {
  Simulation sim(LoadScenario(kSrc + "/scenarios/explore_city.yaml", kShort));
  RunLogs logs(dir_.string(), "--out");
  RunOptions opt;
  opt.logs = &logs;
  const RunResult r = sim.Run(opt);
  ASSERT_NE(r.outcome, Outcome::kCrash) << r.reason;
  const nlohmann::json& m = r.metrics;
  EXPECT_FALSE(m["collided"].get<bool>()) << m["collisions"].dump();
  EXPECT_FALSE(m["ground_contact"].get<bool>());
  EXPECT_GT(m["explored_fraction"].get<double>(), kMinExplored) << m["exploration"].dump();
  EXPECT_GE(m["exploration"]["replans_total"].get<int>(), 2);

  WriteRunOutputs(r, &logs, dir_.string());
  for (const char* f : {"map.bt", "map2d.png", "map3d_top.png", "explored.csv", "metrics.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir_ / f)) << f;
  }
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary((dir_ / "map.bt").string()));
  EXPECT_DOUBLE_EQ(tree.getResolution(), m["exploration"]["map_resolution_m"].get<double>());
  EXPECT_GT(tree.getNumLeafNodes(), 0u);
  long occupied = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) occupied += tree.isNodeOccupied(*it);
  EXPECT_EQ(occupied, m["exploration"]["map_occupied_leaves"].get<long>());
}

}  // namespace
}  // namespace saa::sim
