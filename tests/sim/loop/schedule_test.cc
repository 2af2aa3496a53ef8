// The rate schedule: every rate ticks as often as it says, a rate that cannot be
// scheduled is bad input naming its key, and a run's own logs count the ticks.
#include "sim/loop/schedule.h"

#include <string>

#include <gtest/gtest.h>

#include "sim/base/errors.h"
#include "sim/loop/runner.h"
#include "sim/scenario/scenario.h"

namespace saa::sim {
namespace {

const std::string kSrc = SAA_SOURCE_DIR;

struct Ticks {
  long control = 0, perception = 0, depth = 0, log = 0;
};
Ticks Count(const Schedule& s) {
  Ticks n;
  for (long k = 0; k < s.steps(); ++k) {
    n.control += s.control(k);
    n.perception += s.perception(k);
    n.depth += s.depth(k);
    n.log += s.log(k);
  }
  return n;
}

Scenario WithRates(double physics, double control, double log, double perception, double depth) {
  Scenario sc;
  sc.rates = {physics, control, log};
  sc.saa.enabled = true;
  sc.saa.common.perception_hz = perception;
  sc.explore.enabled = true;
  sc.explore.depth_hz = depth;
  return sc;
}

struct RateCase {
  double physics, control, log, perception, depth;
};
class ScheduleTicks : public ::testing::TestWithParam<RateCase> {};

// Over 2 s each part ticks exactly rate * 2 times, and every other tick falls on a control tick.
TEST_P(ScheduleTicks, EachRateTicksAsOftenAsItSays) {
  const RateCase c = GetParam();
  const Scenario sc = WithRates(c.physics, c.control, c.log, c.perception, c.depth);
  ASSERT_FALSE(CheckRates(RatesOf(sc)).has_value());
  const Schedule s(RatesOf(sc), 2.0);
  EXPECT_EQ(s.steps(), std::lround(2 * c.physics));
  const Ticks n = Count(s);
  EXPECT_EQ(n.control, std::lround(2 * c.control));
  EXPECT_EQ(n.perception, std::lround(2 * c.perception));
  EXPECT_EQ(n.depth, std::lround(2 * c.depth));
  EXPECT_EQ(n.log, std::lround(2 * c.log));
  for (long k = 0; k < s.steps(); ++k) {
    if (s.perception(k) || s.depth(k) || s.log(k)) {
      EXPECT_TRUE(s.control(k)) << "step " << k;
    }
  }
}
INSTANTIATE_TEST_SUITE_P(Rates, ScheduleTicks,
                         ::testing::Values(RateCase{1000, 500, 100, 10, 5}, RateCase{1000, 250, 50, 10, 5},
                                           RateCase{1000, 1000, 1000, 200, 20}, RateCase{2000, 500, 100, 20, 4},
                                           RateCase{500, 100, 100, 25, 1}));

// The measured cases: each was silently run at another rate before.
TEST(Schedule, RatesThatMissTheControlStepAreProblemsNamingTheirKey) {
  struct Bad {
    Scenario sc;
    const char* key;
  };
  const Bad cases[] = {
      {WithRates(1000, 250, 50, 20, 5), "saa.perception_hz"},   // 50 physics steps: not a multiple of 4
      {WithRates(1000, 500, 100, 200, 5), "saa.perception_hz"},  // 5 steps, control every 2
      {WithRates(1000, 500, 1000, 10, 5), "rates.log_hz"},       // logged in a control step
      {WithRates(1000, 500, 100, 10, 3), "explore.depth_hz"},    // 333.3 steps
      {WithRates(1000, 300, 100, 10, 5), "rates.control_hz"},    // 3.33 steps
      {WithRates(1000, 2000, 100, 10, 5), "rates.control_hz"},   // faster than physics
  };
  for (const Bad& b : cases) {
    const auto p = CheckRates(RatesOf(b.sc));
    ASSERT_TRUE(p.has_value()) << b.key;
    EXPECT_EQ(p->key, b.key);
    EXPECT_THROW(Schedule(RatesOf(b.sc), 1.0), std::invalid_argument);
  }
  // Rates of parts that are off are not checked.
  Scenario off = WithRates(1000, 250, 50, 20, 3);
  off.saa.enabled = false;
  off.explore.enabled = false;
  EXPECT_FALSE(CheckRates(RatesOf(off)).has_value());
}

TEST(Schedule, TheLoaderRejectsABadRateWithFileAndKey) {
  // At 250 Hz control, 20 Hz perception (50 physics steps) falls between control steps.
  try {
    LoadScenario(kSrc + "/scenarios/thrown_box.yaml", {"rates.control_hz=250", "rates.log_hz=50"});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("thrown_box.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("saa.perception_hz"), std::string::npos) << what;
    EXPECT_NE(what.find("rates.control_hz"), std::string::npos) << what;
  }
}

// A run's own outputs count its ticks: perception frames and trajectory rows.
TEST(Schedule, AClosedLoopRunTicksAtItsRates) {
  const Scenario sc = LoadScenario(kSrc + "/scenarios/thrown_box.yaml",
                                   {"rates.control_hz=250", "saa.perception_hz=25", "rates.log_hz=50"});
  Simulation sim(sc);
  const RunResult r = sim.Run(1.0);
  EXPECT_EQ(r.metrics["perception_frames"].get<int>(), 25);
  EXPECT_EQ(r.trajectory.size(), 50u);
}

// The scorer runs off the decision path: scoring one frame in 5 or every frame flies
// the same trajectory with the same decisions; only how many frames were scored differs.
TEST(Schedule, ScoringEveryNthFrameChangesNothingFlown) {
  auto run = [](int every) {
    Simulation sim(LoadScenario(kSrc + "/scenarios/thrown_box.yaml",
                                {"metrics.score_every_frames=" + std::to_string(every)}));
    return sim.Run(4.0);
  };
  const RunResult all = run(1), fifth = run(5);
  const int frames = all.metrics["perception_frames"].get<int>();
  EXPECT_EQ(fifth.metrics["perception_frames"].get<int>(), frames);
  EXPECT_EQ(all.metrics["scored_frames"].get<int>(), frames);
  EXPECT_EQ(fifth.metrics["scored_frames"].get<int>(), (frames + 4) / 5);
  for (const char* key : {"avoid_commands", "brake_commands", "min_clearance_m", "pos_rmse_m", "max_tilt_deg"}) {
    EXPECT_EQ(all.metrics[key], fifth.metrics[key]) << key;
  }
  ASSERT_EQ(all.trajectory.size(), fifth.trajectory.size());
  for (size_t i = 0; i < all.trajectory.size(); ++i) {
    ASSERT_EQ(all.trajectory[i].p_W, fifth.trajectory[i].p_W) << "t = " << all.trajectory[i].t;
  }
}

}  // namespace
}  // namespace saa::sim
