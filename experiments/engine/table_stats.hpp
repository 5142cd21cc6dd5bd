// The statistics of a table model (statistics.hpp applied to its rows, docs/statistics.md): each
// row's interval, median and quartiles, its paired comparison with the best row of its block (source
// cell) Holm-adjusted over the block, the rank blocks (Friedman, Nemenyi) and Kendall's τ against
// the thesis's means. Every bootstrap is seeded from the master seed, the table and the cell (so
// rows with equal values get equal intervals), and the tables are built in one thread: the numbers
// are the same for any thread count or sharding.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "experiments/engine/table_model.hpp"

namespace imubench::engine {

inline constexpr double kStatsAlpha = 0.05;       ///< level of the tests, the intervals are 1 − α
inline constexpr std::size_t kRankMinRows = 3;    ///< a rank block needs this many rows ...
inline constexpr std::size_t kRankMinTrials = 5;  ///< ... sharing this many trials

/// The seed of one bootstrap: the master seed and a name (table, cell, row, what is resampled).
std::uint64_t statistics_seed(std::uint64_t master_seed, const std::string& name);

/// row − reference at every work item where both are finite: the mean difference, its BCa interval
/// (statistics_seed-style `seed`) and the Wilcoxon signed-rank test.
PairedDifference paired_difference(const std::map<std::size_t, double>& row, const std::map<std::size_t, double>& reference,
                                   std::uint64_t seed);

/// The shown headline of a row at each work item (the run's metric, or the table's `metric`).
const std::map<std::size_t, double>& headline_by_item(const RowSummary& r, const TableModel& t);

/// Fills every row's uncertainty, the rank blocks and the agreement with the thesis.
void add_statistics(TableModel& t);

}  // namespace imubench::engine
