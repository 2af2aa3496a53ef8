// Closed-loop flight in MuJoCo, parameterised over both vehicles: the M100-class
// quadrotor and the 0.5 kg mini, flown by the same code and default gains.
#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "sim/loop/runner.h"
#include "sim/scenario/scenario.h"

namespace saa::sim {
namespace {

const std::string kSrc = SAA_SOURCE_DIR;

struct VehicleCase {
  const char* name;
  const char* config;  // vehicle YAML, relative to the source tree
  double mass_kg;      // expected compiled mass
};
void PrintTo(const VehicleCase& c, std::ostream* os) { *os << c.name; }

class ClosedLoop : public ::testing::TestWithParam<VehicleCase> {
 protected:
  RunResult Fly(const std::string& scenario, std::vector<std::string> sets = {}) {
    sets.push_back("vehicle=" + kSrc + "/" + GetParam().config);
    Simulation sim(LoadScenario(kSrc + "/" + scenario, sets));
    return sim.Run();
  }
};

// RMS distance to the reference over samples with t >= t0 [m].
double RmsAfter(const RunResult& r, double t0) {
  double sum = 0;
  int n = 0;
  for (const auto& s : r.trajectory) {
    if (s.t < t0) continue;
    sum += (s.p_W - s.p_ref_W).squaredNorm();
    ++n;
  }
  return n ? std::sqrt(sum / n) : INFINITY;
}

TEST_P(ClosedLoop, MassIsReadFromTheModel) {
  Simulation sim(LoadScenario(kSrc + "/scenarios/hover.yaml", {"vehicle=" + kSrc + "/" + GetParam().config}));
  // Sum of the MJCF's geom masses; tolerance is rounding of the literal.
  EXPECT_NEAR(sim.vehicle().body.mass_kg, GetParam().mass_kg, 1e-9);
}

TEST_P(ClosedLoop, HoverHoldsWithinTwoCentimetres) {
  const RunResult r = Fly("scenarios/hover.yaml");
  ASSERT_EQ(r.outcome, Outcome::kPass) << r.reason;
  // After 2 s of settling from the trimmed start.
  EXPECT_LT(RmsAfter(r, 2.0), 0.02);
}

TEST_P(ClosedLoop, FiveMetreStepSettlesFastWithoutOvershoot) {
  const RunResult r = Fly("tests/data/scenarios/step.yaml");
  ASSERT_EQ(r.outcome, Outcome::kPass) << r.reason;
  double max_x = -INFINITY, t_settle = 0;
  for (const auto& s : r.trajectory) {
    max_x = std::max(max_x, s.p_W.x());
    if ((s.p_W - Eigen::Vector3d(5, 0, 2)).norm() > 0.05) t_settle = s.t;  // last time outside 5 cm
  }
  EXPECT_LT(t_settle, 4.0) << "settling time";
  EXPECT_LT(max_x - 5.0, 0.1 * 5.0) << "overshoot beyond 10 % of the step";
}

TEST_P(ClosedLoop, WaypointSquareTracks) {
  const RunResult r = Fly("scenarios/waypoints.yaml");
  ASSERT_EQ(r.outcome, Outcome::kPass) << r.reason;
  EXPECT_LT(r.metrics["pos_rmse_m"].get<double>(), 0.15);
  EXPECT_TRUE(r.metrics["goal_reached"].get<bool>());
}

TEST_P(ClosedLoop, RecoversFromUpsideDown) {
  const RunResult r = Fly("tests/data/scenarios/flip.yaml");
  ASSERT_NE(r.outcome, Outcome::kCrash) << r.reason;
  ASSERT_FALSE(r.trajectory.empty());
  double min_z = INFINITY;
  for (const auto& s : r.trajectory) min_z = std::min(min_z, s.p_W.z());
  const auto& last = r.trajectory.back();
  const double tilt_deg = std::acos(last.q_WB.toRotationMatrix()(2, 2)) * 180 / M_PI;
  EXPECT_LT(tilt_deg, 10.0);
  EXPECT_GT(min_z, 5.0);
}

INSTANTIATE_TEST_SUITE_P(Vehicles, ClosedLoop,
                         ::testing::Values(VehicleCase{"m100", "models/m100.yaml", 2.4},
                                           VehicleCase{"mini", "models/mini.yaml", 0.5}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Determinism, SameScenarioTwiceGivesIdenticalMetrics) {
  auto run = [] {
    Simulation sim(LoadScenario(kSrc + "/scenarios/waypoints.yaml"));
    nlohmann::json m = sim.Run().metrics;
    m.erase("wall_time_s");
    m.erase("real_time_factor");
    return m.dump();
  };
  EXPECT_EQ(run(), run());
}

// What the report (scripts/report) draws from: obstacles.json marks the geoms events
// can move, and metrics.json records the bubble radius the bubble time is measured with.
TEST(RunOutputs, ObstaclesSayWhatMovesAndMetricsRecordTheBubble) {
  Simulation sim(LoadScenario(kSrc + "/scenarios/thrown_box.yaml", {"duration_s=0.01", "saa.enabled=false",
                                                                   "saa.avoid.bubble_radius_m=2.5"}));
  const RunResult r = sim.Run();
  std::map<std::string, bool> moving;
  for (const auto& o : r.obstacles) moving[o["geom"].get<std::string>()] = o["moving"].get<bool>();
  ASSERT_EQ(moving.count("box"), 1u);
  ASSERT_EQ(moving.count("ground"), 1u);
  EXPECT_TRUE(moving["box"]);  // a free body, thrown by the scenario's launch event
  EXPECT_FALSE(moving["ground"]);
  EXPECT_DOUBLE_EQ(r.metrics["bubble_radius_m"].get<double>(), 2.5);
}

}  // namespace
}  // namespace saa::sim
