#pragma once
// Ensemble statistics of per-system tables (base/table.hpp).
#include <vector>

#include "base/table.hpp"

namespace edbd::analysis {

// Mean and standard error across independent systems of tables with the same abscissa: the
// first column is kept, every other column c becomes c (mean) and c_se (standard error of the
// mean over systems; zero for a single system), except per-system error columns "*_err", which
// become the propagated error of the mean, sqrt(sum e^2) / M. Throws if the abscissae differ.
Table ensemble_table(const std::vector<Table>& systems);

}  // namespace edbd::analysis
