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

/// The optimal assignment, then pairs whose cost exceeds `gate` are dropped (seed thesis
/// Algorithm 3: Munkres first, then the gate). Non-finite costs are never assigned.
/// Returns (row, column) pairs.
std::vector<std::pair<int, int>> AssignWithGate(const Eigen::MatrixXd& cost, double gate);

}  // namespace percept::track
