// sim/stats: the intervals and tests against values computed independently, by
// hand or by exact enumeration in rational arithmetic (Python's fractions and
// math.comb), quoted to the digits asserted.
#include "sim/campaign/binomial.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {
using namespace saa::sim::stats;

TEST(Wilson, UpperBoundsWithNoEvents) {
  // k = 0: centre = half-width = (z^2/2)/(n + z^2), so upper = z^2/(n + z^2).
  EXPECT_NEAR(Wilson(0, 100).hi, 0.0369948, 1e-6);  // 3.7 %
  EXPECT_NEAR(Wilson(0, 150).hi, 0.0249711, 1e-6);  // 2.5 %
  EXPECT_EQ(Wilson(0, 100).lo, 0.0);
}

TEST(Wilson, InteriorCounts) {
  const Interval a = Wilson(41, 150);
  EXPECT_NEAR(a.lo, 0.2083404, 1e-6);
  EXPECT_NEAR(a.hi, 0.3496466, 1e-6);
  const Interval b = Wilson(5, 20);
  EXPECT_NEAR(b.lo, 0.1118601, 1e-6);
  EXPECT_NEAR(b.hi, 0.4687050, 1e-6);
  const Interval all = Wilson(20, 20);  // symmetric to 0/20
  EXPECT_NEAR(all.lo, 1 - Wilson(0, 20).hi, 1e-12);
  EXPECT_EQ(Wilson(0, 0).hi, 1.0);
}

TEST(Katz, PlainTable) {
  // RR = 0.2/0.4 = 0.5, se = sqrt(1/10 - 1/50 + 1/20 - 1/50) = sqrt(0.11).
  const RiskRatio r = KatzRiskRatio(10, 50, 20, 50);
  EXPECT_FALSE(r.corrected);
  EXPECT_DOUBLE_EQ(r.point, 0.5);
  EXPECT_NEAR(r.ci.lo, 0.5 * std::exp(-1.96 * std::sqrt(0.11)), 1e-12);
  EXPECT_NEAR(r.ci.lo, 0.2610076, 1e-6);
  EXPECT_NEAR(r.ci.hi, 0.9578264, 1e-6);
}

TEST(Katz, ZeroCellsGetHalfACount) {
  // 0/100 with, 100/100 without: cells 0.5, 100.5 of 101 each.
  const RiskRatio r = KatzRiskRatio(0, 100, 100, 100);
  EXPECT_TRUE(r.corrected);
  EXPECT_DOUBLE_EQ(r.point, 0.0);
  EXPECT_NEAR(r.ci.lo, 0.000313307, 1e-8);
  EXPECT_NEAR(r.ci.hi, 0.0790020, 1e-6);  // near 0.08: wide at small counts
  const RiskRatio s = KatzRiskRatio(41, 150, 150, 150);
  EXPECT_NEAR(s.point, 41.0 / 150, 1e-12);
  EXPECT_NEAR(s.ci.lo, 0.2127744, 1e-6);
  EXPECT_NEAR(s.ci.hi, 0.3573582, 1e-6);
  EXPECT_TRUE(std::isnan(KatzRiskRatio(0, 10, 0, 10).point));  // nothing to reduce
}

TEST(Fisher, HypergeometricTail) {
  EXPECT_NEAR(FisherGreater(0, 50, 1, 50), 0.5, 1e-12);       // the one success falls in either half
  EXPECT_NEAR(FisherGreater(0, 50, 5, 50), 0.0281422, 1e-6);  // C(50,5)/C(100,5)
  EXPECT_NEAR(FisherGreater(10, 50, 15, 50), 0.1779143, 1e-6);
  EXPECT_NEAR(FisherGreater(3, 10, 7, 12), 0.1849250, 1e-6);
  EXPECT_GT(FisherGreater(5, 50, 5, 50), 0.5);           // no change: the tail holds the middle
  EXPECT_NEAR(FisherGreater(7, 20, 0, 20), 1.0, 1e-12);  // a fall is never significant
}

TEST(McNemar, BinomialTailOnDiscordantPairs) {
  EXPECT_DOUBLE_EQ(McNemarGreater(1, 0), 0.5);
  EXPECT_DOUBLE_EQ(McNemarGreater(8, 0), 1.0 / 256);     // 0.0039
  EXPECT_DOUBLE_EQ(McNemarGreater(5, 0), 1.0 / 32);      // paired 10/50 -> 15/50: 0.031, Fisher 0.18
  EXPECT_NEAR(McNemarGreater(6, 3), 0.25390625, 1e-12);  // (84+36+9+1)/512
  EXPECT_DOUBLE_EQ(McNemarGreater(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(McNemarGreater(0, 4), 1.0);
}

TEST(Percentile, InterpolatesLinearly) {
  EXPECT_DOUBLE_EQ(Percentile({3, 1, 2, 4}, 50), 2.5);
  EXPECT_DOUBLE_EQ(Percentile({0, 10}, 5), 0.5);
  EXPECT_DOUBLE_EQ(Percentile({7}, 5), 7);
  EXPECT_DOUBLE_EQ(Percentile({1, 2, 3, 4, 5}, 100), 5);
  EXPECT_DOUBLE_EQ(Percentile({1, 2, 3, 4, 5}, 0), 1);
  EXPECT_TRUE(std::isnan(Percentile({}, 50)));
}

}  // namespace
