#include "analysis/ensemble_table.hpp"

#include <algorithm>
#include <cmath>

namespace edbd::analysis {

namespace {

// Same abscissa up to rounding (1e-9 of its largest magnitude): times since the start of
// production of systems that started at different absolute times differ in the last bits.
bool same_abscissa(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  double scale = 0.0;
  for (const double x : a) scale = std::max(scale, std::abs(x));
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(std::abs(a[i] - b[i]) <= 1e-9 * scale)) return false;
  return true;
}

}  // namespace

Table ensemble_table(const std::vector<Table>& systems) {
  if (systems.empty()) throw std::invalid_argument("ensemble of no systems");
  const Table& first = systems.front();
  for (const Table& t : systems)
    if (t.columns != first.columns || !same_abscissa(t.values.front(), first.values.front()))
      throw std::invalid_argument("table " + first.name +
                                  ": systems differ in columns or abscissa (not the same state point and schedule?)");
  Table out;
  out.name = first.name;
  out.add_column(first.columns.front(), first.values.front());
  const double m = static_cast<double>(systems.size());
  for (std::size_t c = 1; c < first.columns.size(); ++c) {
    const std::string& name = first.columns[c];
    if (name.size() > 4 && name.compare(name.size() - 4, 4, "_err") == 0) {
      // A per-system error column: the error of the ensemble mean it implies, sqrt(sum e^2) / M.
      std::vector<double> propagated(first.rows(), 0.0);
      for (std::size_t r = 0; r < first.rows(); ++r) {
        for (const Table& t : systems) propagated[r] += t.values[c][r] * t.values[c][r];
        propagated[r] = std::sqrt(propagated[r]) / m;
      }
      out.add_column(name, propagated);
      continue;
    }
    std::vector<double> mean(first.rows(), 0.0), se(first.rows(), 0.0);
    for (std::size_t r = 0; r < first.rows(); ++r) {
      for (const Table& t : systems) mean[r] += t.values[c][r] / m;
      if (systems.size() > 1) {
        double var = 0.0;
        for (const Table& t : systems) var += (t.values[c][r] - mean[r]) * (t.values[c][r] - mean[r]);
        se[r] = std::sqrt(var / (m - 1.0) / m);
      }
    }
    out.add_column(first.columns[c], mean);
    out.add_column(first.columns[c] + "_se", se);
  }
  return out;
}

}  // namespace edbd::analysis
