#pragma once
/// Optimal assignment (Hungarian / Kuhn-Munkres) on a rectangular cost matrix, with gating.

#include <Eigen/Core>

#include <utility>
#include <vector>

namespace percept::track {

/// The assignment of rows to columns that minimizes the total cost, each row and column used at
/// most once; with more rows than columns some rows stay unassigned (and vice versa).
/// Returns, per row, its column or -1. Costs must be finite (use a large value for "never").
/// O(n^2 m) for an n x m matrix, n <= m (transposed internally otherwise).
std::vector<int> SolveAssignment(const Eigen::MatrixXd& cost);

/// The gated optimal assignment: the most (row, column) pairs whose cost is finite and at most
/// `gate`, and among those the least total cost. Entries above the gate and non-finite ones are
/// replaced by one bounded sentinel before solving, so they never displace a valid match.
/// Deviation from the seed thesis (Algorithm 3 runs Munkres on the raw costs, then drops pairs
/// above the gate): there an expensive entry can take part in the optimum and cost a valid pair
/// (A-X 1, A-Y 20, B-X 20, B-Y 30 with gate 25.9 keeps one pair; this keeps A-Y and B-X).
/// Returns (row, column) pairs.
std::vector<std::pair<int, int>> AssignWithGate(const Eigen::MatrixXd& cost, double gate);

}  // namespace percept::track
