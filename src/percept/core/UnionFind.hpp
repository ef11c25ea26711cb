#pragma once
/// Disjoint sets over 0..n-1 (union-find with path halving): the single-linkage clustering of
/// the people detector, the fall detector and its baseline. The smaller index becomes the root
/// of a union, so that a set's root is its smallest member and labels do not depend on the
/// order of the unions.

#include <cstddef>
#include <algorithm>
#include <numeric>
#include <vector>

namespace percept {

class UnionFind {
public:
    explicit UnionFind(std::size_t n = 0) { Reset(n); }
    /// n singletons (the storage is kept for reuse).
    void Reset(std::size_t n) {
        parent_.resize(n);
        std::iota(parent_.begin(), parent_.end(), 0);
    }
    /// The root of a's set: its smallest member. Precondition: 0 <= a < size().
    int Find(int a) {
        while (parent_[static_cast<std::size_t>(a)] != a) {
            auto& p = parent_[static_cast<std::size_t>(a)];
            p = parent_[static_cast<std::size_t>(p)];
            a = p;
        }
        return a;
    }
    /// Joins the sets of a and b; false when they were one already.
    bool Unite(int a, int b) {
        const int ra = Find(a), rb = Find(b);
        if (ra == rb) return false;
        parent_[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
        return true;
    }
    std::size_t size() const { return parent_.size(); }

private:
    std::vector<int> parent_;
};

}  // namespace percept
