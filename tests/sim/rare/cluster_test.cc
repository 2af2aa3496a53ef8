#include "sim/rare/cluster.h"

#include <gtest/gtest.h>

#include <cmath>

namespace saa::sim::rare {
namespace {

Draw At(std::vector<double> u, std::vector<int> k = {}) { return Draw{std::move(u), std::move(k), 0}; }

TEST(RareModes, SeparatedGroupsAreModesNumberedByFirstDraw) {
  const std::vector<Draw> f = {At({0.9, 0.9}), At({0.1, 0.1}), At({0.12, 0.1}), At({0.88, 0.91})};
  EXPECT_EQ(Modes(f, 0.15), (std::vector<int>{0, 1, 1, 0}));
}

TEST(RareModes, SingleLinkageChainsNeighboursFartherApartThanLink) {
  // Each step is 0.125 in RMS coordinate difference (0.125 sqrt(2) in 2-D); the
  // ends are 0.625 apart, yet one mode.
  std::vector<Draw> f;
  for (int i = 0; i < 6; ++i) f.push_back(At({0.125 * i, 0.125 * i}));
  EXPECT_EQ(Modes(f, 0.125), std::vector<int>(6, 0));
  EXPECT_EQ(Modes(f, 0.124), (std::vector<int>{0, 1, 2, 3, 4, 5}));
}

TEST(RareModes, LinkIsARootMeanSquareCoordinateDifferenceInAnyDimension) {
  for (int n : {1, 7, 12}) {
    const std::vector<Draw> f = {At(std::vector<double>(n, 0.5)), At(std::vector<double>(n, 0.64))};
    EXPECT_EQ(Modes(f, 0.15), (std::vector<int>{0, 0})) << n << "-D";
    EXPECT_EQ(Modes(f, 0.13), (std::vector<int>{0, 1})) << n << "-D";
  }
}

TEST(RareModes, DifferentChoicesAreNeverOneMode) {
  const std::vector<Draw> f = {At({0.5}, {0}), At({0.5}, {1}), At({0.5}, {0})};
  EXPECT_EQ(Modes(f, 0.5), (std::vector<int>{0, 1, 0}));
}

TEST(RareModes, NoFailureNoMode) { EXPECT_TRUE(Modes({}, 0.15).empty()); }

}  // namespace
}  // namespace saa::sim::rare
