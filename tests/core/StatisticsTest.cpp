// Order statistics on hand-made ranges.
#include "percept/core/Statistics.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace percept {
namespace {

TEST(Statistics, UpperMedianIsTheMiddleOrTheUpperOfTheTwoMiddleOnes) {
    std::vector<double> odd = {5, 1, 4, 2, 3};
    EXPECT_DOUBLE_EQ(UpperMedianInPlace(odd.begin(), odd.end()), 3);
    std::vector<int> even = {4, 1, 3, 2};
    EXPECT_EQ(UpperMedianInPlace(even.begin(), even.end()), 3);
    std::vector<float> one = {7};
    EXPECT_FLOAT_EQ(UpperMedianInPlace(one.begin(), one.end()), 7);
    std::vector<double> prefix = {9, 8, 1, 100, 100};  // only the first three count
    EXPECT_DOUBLE_EQ(UpperMedianInPlace(prefix.begin(), prefix.begin() + 3), 8);
}

TEST(Statistics, RocAucCountsOrderedPairsWithTiesAsHalf) {
    const std::vector<float> pos = {1, 3}, neg = {0, 2, 3};
    EXPECT_DOUBLE_EQ(RocAuc(pos, neg), 3.5 / 6);  // 1>0; 3>0, 3>2, 3=3 half
    EXPECT_DOUBLE_EQ(RocAuc(neg, neg), 0.5);     // a set against itself
    EXPECT_DOUBLE_EQ(RocAuc(std::vector<float>{}, neg), 0.0);
}

}  // namespace
}  // namespace percept
