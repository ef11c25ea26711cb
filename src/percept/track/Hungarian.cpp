#include "percept/track/Hungarian.hpp"

#include "percept/core/Error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace percept::track {

namespace {

// Shortest augmenting paths with row and column potentials, for n <= m. `a` is indexed from 0;
// the potentials u, v and the matching p are indexed from 1, with a dummy row and column 0.
// Returns the column of each row.
std::vector<int> SolveRowsLeqCols(const Eigen::MatrixXd& a) {
    const int n = static_cast<int>(a.rows()), m = static_cast<int>(a.cols());
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
    std::vector<int> p(m + 1, 0), way(m + 1, 0);  // p[j]: row matched to column j (1-based)
    for (int i = 1; i <= n; ++i) {
        p[0] = i;
        int j0 = 0;
        std::vector<double> minv(m + 1, inf);
        std::vector<char> used(m + 1, 0);
        do {
            used[j0] = 1;
            const int i0 = p[j0];
            double delta = inf;
            int j1 = 0;
            for (int j = 1; j <= m; ++j) {
                if (used[j]) continue;
                const double cur = a(i0 - 1, j - 1) - u[i0] - v[j];
                if (cur < minv[j]) {
                    minv[j] = cur;
                    way[j] = j0;
                }
                if (minv[j] < delta) {
                    delta = minv[j];
                    j1 = j;
                }
            }
            for (int j = 0; j <= m; ++j) {
                if (used[j]) {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
        } while (p[j0] != 0);
        do {  // augment along the path
            const int j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
        } while (j0 != 0);
    }
    std::vector<int> row_to_col(n, -1);
    for (int j = 1; j <= m; ++j) {
        if (p[j] != 0) row_to_col[p[j] - 1] = j - 1;
    }
    return row_to_col;
}

}  // namespace

std::vector<int> SolveAssignment(const Eigen::MatrixXd& cost) {
    PERCEPT_ENSURE(cost.allFinite(), "assignment costs must be finite");
    const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
    if (n == 0 || m == 0) return std::vector<int>(n, -1);
    if (n <= m) return SolveRowsLeqCols(cost);
    const std::vector<int> col_to_row = SolveRowsLeqCols(cost.transpose());
    std::vector<int> row_to_col(n, -1);
    for (int j = 0; j < m; ++j) {
        if (col_to_row[j] >= 0) row_to_col[col_to_row[j]] = j;
    }
    return row_to_col;
}

std::vector<std::pair<int, int>> AssignWithGate(const Eigen::MatrixXd& cost, double gate) {
    // Valid entries are shifted to [0, range]; every other entry becomes one sentinel larger
    // than the total of any k = min(n, m) valid entries, so trading a sentinel for a valid
    // entry always lowers the total: the solver maximizes the number of valid pairs first,
    // then minimizes their cost. The sentinel stays ~k * range, so potentials stay small and
    // near-ties are kept (a 1e12 "never" would swamp them).
    const auto valid = [gate](double v) { return std::isfinite(v) && v <= gate; };
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (Eigen::Index i = 0; i < cost.size(); ++i) {
        const double v = cost.data()[i];
        if (!valid(v)) continue;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    std::vector<std::pair<int, int>> pairs;
    if (!(lo <= hi)) return pairs;  // nothing within the gate (or an empty matrix)
    const double range = hi - lo;
    const double k = static_cast<double>(std::min(cost.rows(), cost.cols()));
    const double sentinel = (k + 1.0) * (range + 1.0);
    Eigen::MatrixXd c(cost.rows(), cost.cols());
    for (Eigen::Index i = 0; i < c.size(); ++i) {
        const double v = cost.data()[i];
        c.data()[i] = valid(v) ? v - lo : sentinel;
    }
    const std::vector<int> rows = SolveAssignment(c);
    for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
        const int col = rows[r];
        if (col >= 0 && valid(cost(r, col))) pairs.emplace_back(r, col);
    }
    return pairs;
}

}  // namespace percept::track
