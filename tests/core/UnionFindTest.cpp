// Disjoint sets: roots are the smallest members, whatever the order of the unions.
#include "percept/core/UnionFind.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace percept {
namespace {

TEST(UnionFind, RootsAreTheSmallestMembersWhateverTheOrder) {
    UnionFind u(6);
    EXPECT_TRUE(u.Unite(5, 3));
    EXPECT_TRUE(u.Unite(3, 4));
    EXPECT_FALSE(u.Unite(4, 5));  // one set already
    EXPECT_TRUE(u.Unite(2, 0));
    for (int a : {3, 4, 5}) EXPECT_EQ(u.Find(a), 3);
    for (int a : {0, 2}) EXPECT_EQ(u.Find(a), 0);
    EXPECT_EQ(u.Find(1), 1);
    u.Reset(2);
    EXPECT_EQ(u.size(), 2u);
    EXPECT_EQ(u.Find(1), 1);
}

// Against a brute-force labelling (repeated relabelling until stable) on random unions.
TEST(UnionFind, AgreesWithBruteForceOnRandomUnions) {
    std::mt19937 rng(7);
    for (int trial = 0; trial < 20; ++trial) {
        const int n = 50;
        UnionFind u(n);
        std::vector<int> label(n);
        for (int i = 0; i < n; ++i) label[static_cast<std::size_t>(i)] = i;
        std::uniform_int_distribution<int> pick(0, n - 1);
        for (int k = 0; k < 30; ++k) {
            const int a = pick(rng), b = pick(rng);
            u.Unite(a, b);
            const int la = label[static_cast<std::size_t>(a)], lb = label[static_cast<std::size_t>(b)];
            const int keep = std::min(la, lb), drop = std::max(la, lb);
            for (int& l : label)
                if (l == drop) l = keep;
        }
        for (int i = 0; i < n; ++i) EXPECT_EQ(u.Find(i), label[static_cast<std::size_t>(i)]) << i;
    }
}

}  // namespace
}  // namespace percept
