// Sense and avoid in closed loop (Godaliyadda et al.'s Algorithm 1 on rendered stereo), on
// short variants of the suite's scenarios with their fixed seeds: no collision,
// avoid commands issued, goal reached where there is one; and with the SAA off,
// the tree and the thrown box hit the drone, which shows the SAA is what saves it.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/loop/runner.h"
#include "sim/scenario/scenario.h"

namespace saa::sim {
namespace {

const std::string kSrc = SAA_SOURCE_DIR;

nlohmann::json Fly(const std::string& scenario, const std::vector<std::string>& sets) {
  Simulation sim(LoadScenario(kSrc + "/scenarios/" + scenario, sets));
  const RunResult r = sim.Run();
  EXPECT_NE(r.outcome, Outcome::kCrash) << r.reason;
  return r.metrics;
}

struct Case {
  const char* scenario;
  std::vector<std::string> sets;  // what makes it the short variant
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.scenario; }

class SaaScenario : public ::testing::TestWithParam<Case> {};

TEST_P(SaaScenario, AvoidsWithoutCollisionAndReachesTheGoal) {
  const nlohmann::json m = Fly(GetParam().scenario, GetParam().sets);
  EXPECT_FALSE(m["collided"].get<bool>()) << m["collisions"].dump();
  EXPECT_FALSE(m["ground_contact"].get<bool>());
  EXPECT_GT(m["avoid_commands"].get<int>(), 0);
  EXPECT_TRUE(m["goal_reached"].get<bool>());
  EXPECT_EQ(m["result"], "pass") << m["reason"];
}

INSTANTIATE_TEST_SUITE_P(
    Short, SaaScenario,
    ::testing::Values(Case{"tree_approach.yaml", {"duration_s=13"}},
                      Case{"thrown_box.yaml", {"duration_s=9"}},
                      Case{"side_threat.yaml", {"duration_s=13"}},
                      Case{"forest.yaml", {"mission.waypoints=[[10, 0, 2]]", "duration_s=14"}}),
    [](const auto& info) {
      std::string n = info.param.scenario;
      return n.substr(0, n.find('.'));
    });

TEST(SaaOff, TreeApproachCollides) {
  const nlohmann::json m = Fly("tree_approach.yaml", {"duration_s=8", "saa.enabled=false"});
  EXPECT_TRUE(m["collided"].get<bool>());
}

TEST(SaaOff, ThrownBoxHitsTheDrone) {
  const nlohmann::json m = Fly("thrown_box.yaml", {"duration_s=6", "saa.enabled=false"});
  ASSERT_TRUE(m["collided"].get<bool>());
  EXPECT_EQ(m["collisions"][0]["other_geom"], "box");
}

TEST(NoisyTree, FiltersRejectNoiseWhileTheTreeStaysFound) {
  // Every frame scored, so the noise counts cover the whole flight (the default scores
  // one in five).
  const nlohmann::json noisy = Fly("noisy_tree.yaml", {"metrics.score_every_frames=1"});
  // The same flight without noise, as the recall reference.
  const nlohmann::json clean = Fly("noisy_tree.yaml", {"metrics.score_every_frames=1", "noise.image_sigma=0",
                                                      "noise.right_offset_steps=0", "noise.blobs_per_frame=0",
                                                      "noise.drop_prob=0", "noise.attitude_sigma_deg=0"});
  EXPECT_FALSE(noisy["collided"].get<bool>());
  EXPECT_TRUE(noisy["goal_reached"].get<bool>());
  EXPECT_GT(noisy["noise_cells_injected"].get<int>(), 100);
  // The CC and temporal filters reject at least 90 % of the noise cells...
  EXPECT_GE(noisy["noise_rejected_pct"].get<double>(), 90.0);
  // ...while the tree's recall stays within 10 points of the noise-free flight.
  EXPECT_NEAR(noisy["og_recall"].get<double>(), clean["og_recall"].get<double>(), 0.10);
  EXPECT_GT(noisy["dropped_frames"].get<int>(), 0);
}

}  // namespace
}  // namespace saa::sim
