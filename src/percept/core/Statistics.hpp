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

}  // namespace percept
