#pragma once
// A named-column table of doubles: what the analysis and the theory curves hand to the writers
// (io/tables.hpp: HDF5 and CSV). A plain value type below both.
#include <stdexcept>
#include <string>
#include <vector>

namespace edbd {

struct Table {
  std::string name;                        // e.g. "msd"
  std::vector<std::string> columns;        // first column: the abscissa (lag, r, k, time)
  std::vector<std::vector<double>> values;  // values[c][row]

  void add_column(std::string column, std::vector<double> data) {
    if (!values.empty() && data.size() != values.front().size())
      throw std::invalid_argument("table " + name + ": column " + column + " has another length");
    columns.push_back(std::move(column));
    values.push_back(std::move(data));
  }
  std::size_t rows() const { return values.empty() ? 0 : values.front().size(); }
  const std::vector<double>& column(const std::string& c) const {
    for (std::size_t k = 0; k < columns.size(); ++k)
      if (columns[k] == c) return values[k];
    throw std::invalid_argument("table " + name + " has no column " + c);
  }
};

}  // namespace edbd
