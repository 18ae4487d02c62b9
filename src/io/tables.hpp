#pragma once
// Writers for analysis tables: CSV (for plotting) and an HDF5 results file.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "base/table.hpp"
#include "io/provenance.hpp"

namespace edbd::io {

// CSV with a header line of column names; numbers in shortest round-trip form. Atomic.
void write_csv(const std::filesystem::path& path, const Table& table);

// One group per table (a dataset per column) plus /scalars (value, error and, for NaN, reason) and
// /provenance. Atomic.
// A scalar whose preconditions fail is NaN with the reason, written as the string attribute
// "reason" beside value and error.
struct ScalarResult {
  double value = 0.0, error = 0.0;
  std::string reason;  // why value is NaN ("" for a number)
};
void write_results_file(const std::filesystem::path& path, const std::vector<Table>& tables,
                        const std::map<std::string, ScalarResult>& scalars, const Provenance& provenance);

// The results file and one CSV per table (csv_paths[i] for tables[i]), all or none
// (write_all_atomically): a failure (a full disk) leaves every file as it was.
void write_results_and_csvs(const std::filesystem::path& path, const std::vector<Table>& tables,
                            const std::map<std::string, ScalarResult>& scalars, const Provenance& provenance,
                            const std::vector<std::filesystem::path>& csv_paths);

}  // namespace edbd::io
