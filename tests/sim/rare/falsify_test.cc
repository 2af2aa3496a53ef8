#include "sim/rare/falsify.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "sim/base/errors.h"
#include "tests/sim/rare/limit_states.h"

namespace saa::sim::rare {
namespace {

using test::Cube;
using test::Has;

double Distance(const std::vector<double>& u, const std::vector<double>& c) {
  double d2 = 0;
  for (size_t i = 0; i < u.size(); ++i) d2 += (u[i] - c[i]) * (u[i] - c[i]);
  return std::sqrt(d2);
}

// A throw-like space: seven ranges and a choice of three objects.
Space Throw() {
  Space s = Cube(7);
  s.choices.push_back({"object", {0.6, 0.3, 0.1}});
  return s;
}

// A clearance-like cone: |u - u*| - 0.1, 0.1 lower for object 2; the minimum is
// -0.2 at u* with object 2, and the failures (<= 0) fill balls of radius 0.1 and
// 0.2 around u*, 4.7e-7 and 6.0e-5 of the cube: out of a uniform search's reach.
const std::vector<double> kMinimum = {0.75, 0.25, 0.7, 0.3, 0.75, 0.3, 0.6};
std::vector<double> Cone(const std::vector<Draw>& batch) {
  std::vector<double> r;
  for (const Draw& d : batch) r.push_back(Distance(d.u, kMinimum) - 0.1 - 0.1 * (d.k[0] == 2));
  return r;
}

TEST(RareFalsify, ThePlanGivesTheGenerationSizeBeforeRunning) {
  FalsifyOptions o;
  o.budget = 810;
  const FalsifyPlan plan = PlanFalsify(Throw(), o);
  EXPECT_EQ(plan.generation_size, 40);  // 5 per range and per choice
  EXPECT_EQ(plan.generations, 20);
  EXPECT_EQ(PlanFalsify(Cube(7), o).generation_size, 35);
}

TEST(RareFalsify, FindsTheKnownMinimumWithinItsBudget) {
  for (uint64_t seed = 0; seed < 10; ++seed) {
    FalsifyOptions o;
    o.budget = 800;
    o.seed = seed;
    const Falsification f = Falsify(Throw(), Cone, o);
    EXPECT_EQ(f.runs, 800);
    const Evaluated& least = f.points[f.least];
    EXPECT_LE(least.robustness, -0.2 + 0.01) << "seed " << seed;
    EXPECT_EQ(least.draw.k[0], 2) << "seed " << seed;
    EXPECT_GT(f.best[0], least.robustness + 0.1) << "seed " << seed;  // the uniform first generation: far
    std::printf("seed %d: least %.4f (object %d), first generation's %.4f\n", static_cast<int>(seed),
                least.robustness, least.draw.k[0], f.best[0]);
    EXPECT_LE(f.best.back(), -0.2 + 0.01) << "seed " << seed;
  }
}

TEST(RareFalsify, SameSeedRepeatsItselfExactly) {
  FalsifyOptions o;
  o.budget = 400;
  o.seed = 5;
  const Falsification a = Falsify(Throw(), Cone, o), b = Falsify(Throw(), Cone, o);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    ASSERT_EQ(a.points[i].draw.u, b.points[i].draw.u) << i;
    ASSERT_EQ(a.points[i].draw.k, b.points[i].draw.k) << i;
    ASSERT_EQ(a.points[i].draw.seed, b.points[i].draw.seed) << i;
    ASSERT_EQ(a.points[i].robustness, b.points[i].robustness) << i;
  }
  EXPECT_EQ(a.best, b.best);
  o.seed = 6;
  EXPECT_NE(Falsify(Throw(), Cone, o).points[0].draw.u, a.points[0].draw.u);
}

// Each generation is one batch of generation_size; run i is seeded DrawSeed(seed, i).
TEST(RareFalsify, EachGenerationIsOneBatchAndEachRunSeededByItsIndex) {
  std::vector<size_t> batches;
  const Model recording = [&](const std::vector<Draw>& batch) {
    batches.push_back(batch.size());
    return Cone(batch);
  };
  FalsifyOptions o;
  o.budget = 130;
  o.seed = 2;
  const Falsification f = Falsify(Throw(), recording, o);
  EXPECT_EQ(batches, (std::vector<size_t>{40, 40, 40}));
  EXPECT_EQ(f.runs, 120);
  ASSERT_EQ(f.best.size(), 3u);
  for (int i = 0; i < f.runs; ++i) {
    ASSERT_EQ(f.points[i].draw.seed, DrawSeed(2, i));
    ASSERT_EQ(f.points[i].generation, i / 40);
  }
}

// Two basins of failure, 1.6 apart: every seed's search settles in one; its
// failures form one mode per basin reached, none spanning both.
TEST(RareFalsify, FailuresClusterIntoOneModePerBasin) {
  const std::vector<double> a(7, 0.2), b(7, 0.8);
  const Model basins = [&](const std::vector<Draw>& batch) {
    std::vector<double> r;
    for (const Draw& d : batch) r.push_back(std::min(Distance(d.u, a) - 0.5, Distance(d.u, b) - 0.45));
    return r;
  };
  for (uint64_t seed = 0; seed < 10; ++seed) {
    FalsifyOptions o;
    o.budget = 700;
    o.seed = seed;
    const Falsification f = Falsify(Cube(7), basins, o);
    ASSERT_GT(f.failures.size(), 100u) << "seed " << seed;
    std::set<int> in_a, in_b;
    for (size_t i = 0; i < f.failures.size(); ++i) {
      const Draw& d = f.points[f.failures[i]].draw;
      EXPECT_LE(f.points[f.failures[i]].robustness, 0);
      (Distance(d.u, a) < 0.5 ? in_a : in_b).insert(f.mode[i]);
    }
    EXPECT_LE(in_a.size(), 1u) << "seed " << seed;
    EXPECT_LE(in_b.size(), 1u) << "seed " << seed;
    EXPECT_EQ(f.modes, static_cast<int>(in_a.size() + in_b.size())) << "seed " << seed;
    for (int m : in_a) EXPECT_EQ(in_b.count(m), 0u) << "seed " << seed;
  }
}

// The InputError Falsify gives ("" when none).
std::string Complaint(const Space& space, int budget) {
  FalsifyOptions o;
  o.budget = budget;
  try {
    Falsify(space, Cone, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RareFalsify, BadInputIsAnErrorNamingWhatIsWrong) {
  EXPECT_PRED2(Has, Complaint(Throw(), 79), "budget 79 runs is below two generations of 40 runs (80)");
  EXPECT_PRED2(Has, Complaint(Space{}, 800), "no range");
  Space narrow = Throw();
  narrow.ranges[0] = {"speed_mps", 4, 4};
  EXPECT_PRED2(Has, Complaint(narrow, 800), "range speed_mps [4, 4] has zero width");
}

}  // namespace
}  // namespace saa::sim::rare
