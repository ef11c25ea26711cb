#pragma once
/// Small order statistics shared by the trackers, the lifting and the evaluation.

#include <algorithm>
#include <iterator>

namespace percept {

/// The element of rank n / 2 of [first, last) (the median for odd n, the upper of the two
/// middle ones for even n), found by partial sorting: the range is reordered. Precondition: the
/// range is not empty.
template <class RandomIt>
auto UpperMedianInPlace(RandomIt first, RandomIt last) {
    const auto mid = first + std::distance(first, last) / 2;
    std::nth_element(first, mid, last);
    return *mid;
}

/// The area under the ROC curve of `positives` against `negatives`: the share of (positive,
/// negative) pairs the positive scores higher, ties counting half; 0 when either is empty.
template <class Scores>
double RocAuc(const Scores& positives, const Scores& negatives) {
    if (std::empty(positives) || std::empty(negatives)) return 0.0;
    double wins = 0;
    for (const auto p : positives)
        for (const auto n : negatives) wins += p > n ? 1.0 : (p == n ? 0.5 : 0.0);
    return wins / (double(std::size(positives)) * double(std::size(negatives)));
}

}  // namespace percept
