#include "sim/rare/space.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "sim/base/errors.h"

namespace saa::sim::rare {
namespace {

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

Space TwoRanges() { return Space{{{"speed_mps", 2, 6}, {"bearing_deg", -90, 90}}, {}}; }

// The InputError message CheckSpace gives for space ("" when it passes).
std::string Complaint(const Space& space) {
  try {
    CheckSpace(space);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RareSpace, CheckSpaceAcceptsRangesAndChoices) {
  Space s = TwoRanges();
  s.choices.push_back({"object", {0.25, 0.75}});
  EXPECT_EQ(Complaint(s), "");
}

TEST(RareSpace, ZeroDimensionsIsAnError) {
  Space s;
  s.choices.push_back({"object", {1}});
  EXPECT_PRED2(Has, Complaint(s), "no range");
}

TEST(RareSpace, ARangeOfZeroWidthIsAnErrorNamingIt) {
  Space s = TwoRanges();
  s.ranges[1] = {"miss_m", 0.5, 0.5};
  EXPECT_PRED2(Has, Complaint(s), "range miss_m [0.5, 0.5] has zero width");
}

TEST(RareSpace, AReversedOrInfiniteRangeIsAnErrorNamingIt) {
  Space s = TwoRanges();
  s.ranges[0] = {"speed_mps", 6, 2};
  EXPECT_PRED2(Has, Complaint(s), "range speed_mps [6, 2] is reversed");
  s.ranges[0] = {"speed_mps", 2, std::numeric_limits<double>::infinity()};
  EXPECT_PRED2(Has, Complaint(s), "range speed_mps [2, inf] is not finite");
}

TEST(RareSpace, BadChoicesAreErrorsNamingThem) {
  Space s = TwoRanges();
  s.choices = {{"object", {}}};
  EXPECT_PRED2(Has, Complaint(s), "choice object has no option");
  s.choices = {{"object", {1.2, -0.2}}};
  EXPECT_PRED2(Has, Complaint(s), "choice object has a negative probability");
  s.choices = {{"object", {0.5, 0.4}}};
  EXPECT_PRED2(Has, Complaint(s), "choice object: the probabilities sum to 0.9, not 1");
}

TEST(RareSpace, StrataAreEveryCombinationWithPositiveProbabilityAndItsWeight) {
  Space s = TwoRanges();
  s.choices = {{"object", {0.5, 0, 0.5}}, {"side", {0.2, 0.8}}};
  const std::vector<Stratum> strata = Strata(s);
  ASSERT_EQ(strata.size(), 4u);  // option 1 of object is never drawn
  EXPECT_EQ(strata[0].k, (std::vector<int>{0, 0}));
  EXPECT_EQ(strata[1].k, (std::vector<int>{0, 1}));
  EXPECT_EQ(strata[2].k, (std::vector<int>{2, 0}));
  EXPECT_EQ(strata[3].k, (std::vector<int>{2, 1}));
  EXPECT_DOUBLE_EQ(strata[1].weight, 0.4);
  EXPECT_DOUBLE_EQ(strata[2].weight, 0.1);
  ASSERT_EQ(Strata(TwoRanges()).size(), 1u);  // no choice: one stratum of weight 1
  EXPECT_EQ(Strata(TwoRanges())[0].weight, 1);
}

TEST(RareSpace, DrawSeedDependsOnSeedAndIndexAndRepeats) {
  std::set<uint64_t> seen;
  for (uint64_t seed : {0u, 1u, 2u}) {
    for (uint64_t i = 0; i < 1000; ++i) seen.insert(DrawSeed(seed, i));
  }
  EXPECT_EQ(seen.size(), 3000u);
  EXPECT_EQ(DrawSeed(7, 11), DrawSeed(7, 11));
}

TEST(RareSpace, ValuesMapUOntoTheRanges) {
  const std::vector<double> x = Values(TwoRanges(), Draw{{0.25, 1}, {}, 0});
  EXPECT_DOUBLE_EQ(x[0], 3);
  EXPECT_DOUBLE_EQ(x[1], 90);
}

TEST(RareSpace, EvaluateRefusesAWrongCountOrNaN) {
  const std::vector<Draw> batch(3, Draw{{0.5, 0.5}, {}, 0});
  const Model short_by_one = [](const std::vector<Draw>& b) { return std::vector<double>(b.size() - 1, 1.0); };
  EXPECT_THROW(Evaluate(short_by_one, batch), std::runtime_error);
  const Model nan_at_1 = [](const std::vector<Draw>&) {
    return std::vector<double>{1, std::numeric_limits<double>::quiet_NaN(), 1};
  };
  try {
    Evaluate(nan_at_1, batch);
    FAIL() << "NaN accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_PRED2(Has, e.what(), "NaN for draw 1");
  }
}

}  // namespace
}  // namespace saa::sim::rare
