#include "sim/rare/estimate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/base/errors.h"
#include "tests/sim/rare/limit_states.h"

namespace saa::sim::rare {
namespace {

using test::Cube;
using test::Has;

constexpr int kDims = 7;     // a throw encounter's drawn ranges
constexpr int kSeeds = 50;   // estimates per acceptance case
constexpr int kMaxRuns = 4000;

struct Figures {
  double median_error = 0;  // relative to the truth
  int covered = 0;          // of kSeeds, ci95 holding the truth
  int max_runs = 0;
  double mean_cov = 0;
};

// seeds estimates of model's probability, against the truth p.
Figures Measure(const Model& model, double p, EstimateOptions options, int seeds = kSeeds) {
  std::vector<double> error;
  Figures f;
  for (int seed = 0; seed < seeds; ++seed) {
    options.seed = seed;
    const Estimate e = EstimateProbability(Cube(kDims), model, options);
    error.push_back(std::abs(e.probability - p) / p);
    f.covered += e.lo <= p && p <= e.hi;
    f.max_runs = std::max(f.max_runs, e.runs);
    f.mean_cov += e.cov / seeds;
  }
  std::nth_element(error.begin(), error.begin() + seeds / 2, error.end());
  f.median_error = error[seeds / 2];
  std::printf("%s at p %g: median relative error %.3f, ci95 covers %d/%d, max runs %d, mean cov %.3f\n",
              options.estimator == Estimator::kNais ? "NAIS" : "SubsetSampling", p, f.median_error, f.covered,
              seeds, f.max_runs, f.mean_cov);
  return f;
}

// The acceptance: over 50 seeds, median relative error <= 30 % with at most 4,000
// runs per estimate, and the 95 % interval covering the truth in >= 42 of 50.
void ExpectAccepted(const Figures& f) {
  EXPECT_LE(f.median_error, 0.30);
  EXPECT_LE(f.max_runs, kMaxRuns);
  EXPECT_GE(f.covered, 42);
}

TEST(RareEstimate, LinearAt1e3) { ExpectAccepted(Measure(test::Linear(1e-3), 1e-3, {})); }
TEST(RareEstimate, LinearAt1e4) { ExpectAccepted(Measure(test::Linear(1e-4), 1e-4, {})); }
TEST(RareEstimate, SeriesOfTwoRegionsAt1e4) { ExpectAccepted(Measure(test::Series(1e-4), 1e-4, {})); }

// The default: NAIS against subset sampling with the same runs per level (and its
// own conditional probability, 0.1), on the linear limit state at 1e-4, over 20
// seeds (over 50: 0.052 and 48/50 against 0.383 and 29/50).
TEST(RareEstimate, NaisErrsLessThanSubsetSamplingWithFewerRuns) {
  const Figures nais = Measure(test::Linear(1e-4), 1e-4, {}, 20);
  EstimateOptions subset;
  subset.estimator = Estimator::kSubset;
  subset.rho = 0.1;
  const Figures ss = Measure(test::Linear(1e-4), 1e-4, subset, 20);
  EXPECT_LT(nais.median_error, ss.median_error / 2);
  EXPECT_GT(nais.covered, ss.covered);
  EXPECT_LE(nais.max_runs, ss.max_runs);
}

TEST(RareEstimate, SameSeedRepeatsItself) {
  EstimateOptions o;
  o.seed = 3;
  const Estimate a = EstimateProbability(Cube(kDims), test::Linear(1e-3), o);
  const Estimate b = EstimateProbability(Cube(kDims), test::Linear(1e-3), o);
  EXPECT_EQ(a.probability, b.probability);
  EXPECT_EQ(a.hi, b.hi);
  EXPECT_EQ(a.runs, b.runs);
  o.seed = 4;
  EXPECT_NE(EstimateProbability(Cube(kDims), test::Linear(1e-3), o).probability, a.probability);
}

// Every run's seed is DrawSeed(the estimate's seed, its index), in evaluation
// order, and each level comes as one batch of level_size.
TEST(RareEstimate, EachLevelIsOneBatchAndEachRunSeededByItsIndex) {
  std::vector<uint64_t> seeds;
  std::vector<size_t> batches;
  const Model linear = test::Linear(1e-3);
  const Model recording = [&](const std::vector<Draw>& batch) {
    batches.push_back(batch.size());
    for (const Draw& d : batch) seeds.push_back(d.seed);
    return linear(batch);
  };
  EstimateOptions o;
  o.seed = 9;
  const Estimate e = EstimateProbability(Cube(kDims), recording, o);
  ASSERT_EQ(static_cast<int>(seeds.size()), e.runs);
  for (size_t i = 0; i < seeds.size(); ++i) ASSERT_EQ(seeds[i], DrawSeed(9, i)) << i;
  EXPECT_EQ(static_cast<int>(batches.size()), e.strata[0].levels);
  for (size_t n : batches) EXPECT_EQ(static_cast<int>(n), o.level_size);
}

// Choices are strata: p = sum w p_s, var = sum w^2 var_s.
TEST(RareEstimate, ChoicesAreStrataCombinedByTheirProbabilities) {
  Space space = Cube(kDims);
  space.choices.push_back({"object", {0.75, 0.25}});
  const Model at_1e3 = test::Linear(1e-3), at_1e4 = test::Linear(1e-4);
  const Model by_object = [&](const std::vector<Draw>& batch) {
    return batch[0].k[0] == 0 ? at_1e3(batch) : at_1e4(batch);  // a batch is one stratum's
  };
  const double truth = 0.75e-3 + 0.25e-4;
  const Estimate e = EstimateProbability(space, by_object, {});
  ASSERT_EQ(e.strata.size(), 2u);
  const StratumEstimate &s0 = e.strata[0], &s1 = e.strata[1];
  EXPECT_DOUBLE_EQ(e.probability, 0.75 * s0.probability + 0.25 * s1.probability);
  const double sd = std::sqrt(0.75 * 0.75 * s0.variance + 0.25 * 0.25 * s1.variance);
  EXPECT_DOUBLE_EQ(e.hi, e.probability + 1.96 * sd);
  EXPECT_DOUBLE_EQ(e.cov, sd / e.probability);
  EXPECT_DOUBLE_EQ(e.mc_equivalent_runs, (1 - e.probability) / (e.probability * e.cov * e.cov));
  EXPECT_EQ(e.runs, s0.runs + s1.runs);
  EXPECT_LE(e.lo, truth);
  EXPECT_GE(e.hi, truth);
  EXPECT_EQ(e.estimator, "NAIS");
}

// An event that is not rare: the first level's quantile is below the threshold,
// so that level alone is the estimate, plain Monte Carlo.
TEST(RareEstimate, ACommonEventIsPlainMonteCarloOnOneLevel) {
  const Model linear = test::Linear(0.3);
  const Estimate e = EstimateProbability(Cube(kDims), linear, {});
  EXPECT_EQ(e.runs, 800);
  EXPECT_EQ(e.strata[0].levels, 1);
  const double p = e.probability;
  EXPECT_NEAR(e.strata[0].variance, p * (1 - p) / 799, 1e-12);  // the unbiased binomial variance
  EXPECT_LE(e.lo, 0.3);
  EXPECT_GE(e.hi, 0.3);
}

// A stratum that never fails stops after max_levels and reports its first level's
// Monte Carlo: none of 800, under the Clopper-Pearson bound 1 - 0.025^(1/800).
TEST(RareEstimate, AnEventThatNeverHappensStopsAtMaxLevelsWithItsBound) {
  const Model safe = [](const std::vector<Draw>& batch) { return std::vector<double>(batch.size(), 1.0); };
  EstimateOptions o;
  o.max_levels = 3;
  const Estimate e = EstimateProbability(Cube(kDims), safe, o);
  EXPECT_FALSE(e.strata[0].reached);
  EXPECT_EQ(e.strata[0].levels, 3);
  EXPECT_EQ(e.runs, 3 * 800);
  EXPECT_EQ(e.probability, 0);
  EXPECT_NEAR(e.hi, 1 - std::pow(0.025, 1.0 / 800), 1e-9);
  EXPECT_TRUE(std::isnan(e.cov));
}

// The error Estimate gives for space and options ("" when none).
std::string Complaint(const Space& space, const EstimateOptions& o) {
  try {
    EstimateProbability(space, test::Linear(1e-3), o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RareEstimate, BadInputIsAnErrorNamingWhatIsWrong) {
  EXPECT_PRED2(Has, Complaint(Space{}, {}), "no range");
  Space narrow = Cube(kDims);
  narrow.ranges[2] = {"elevation_deg", 10, 10};
  EXPECT_PRED2(Has, Complaint(narrow, {}), "range elevation_deg [10, 10] has zero width");
  EstimateOptions o;
  o.level_size = 1;
  EXPECT_PRED2(Has, Complaint(Cube(kDims), o), "level size 1");
  o = {};
  o.rho = 1;
  EXPECT_PRED2(Has, Complaint(Cube(kDims), o), "rho 1");
  o = {};
  o.max_levels = 0;
  EXPECT_PRED2(Has, Complaint(Cube(kDims), o), "max levels 0");
}

}  // namespace
}  // namespace saa::sim::rare
