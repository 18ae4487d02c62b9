#include "io/tables.hpp"

#include <stdexcept>

#include "base/number_text.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5.hpp"

namespace edbd::io {

namespace {

std::string csv_text(const Table& table) {
  std::string text;
  for (std::size_t c = 0; c < table.columns.size(); ++c) text += (c ? "," : "") + table.columns[c];
  text += '\n';
  for (std::size_t r = 0; r < table.rows(); ++r) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      if (c) text += ',';
      append_real(text, table.values[c][r], RealStyle::plain);
    }
    text += '\n';
  }
  return text;
}

void write_results_to(const std::filesystem::path& tmp, const std::string& name, const std::vector<Table>& tables,
                      const std::map<std::string, ScalarResult>& scalars, const Provenance& provenance) {
  H5File file = H5File::create(tmp, name);
  file.write_string_attribute("/", "format", "edbd-analysis");
  file.write_attribute<int32_t>("/", "schema_version", 1);
  for (const Table& t : tables) {
    file.create_group("/" + t.name);
    for (std::size_t c = 0; c < t.columns.size(); ++c)
      file.write_dataset<double>("/" + t.name + "/" + t.columns[c], t.values[c].data(),
                                 {static_cast<hsize_t>(t.rows())});
  }
  file.create_group("/scalars");
  for (const auto& [scalar, s] : scalars) {
    file.create_group("/scalars/" + scalar);
    file.write_attribute<double>("/scalars/" + scalar, "value", s.value);
    file.write_attribute<double>("/scalars/" + scalar, "error", s.error);
    if (!s.reason.empty()) file.write_string_attribute("/scalars/" + scalar, "reason", s.reason);
  }
  write_provenance(file, "/provenance", provenance);
  file.close();
}

}  // namespace

void write_csv(const std::filesystem::path& path, const Table& table) {
  write_atomically(path, [&](const std::filesystem::path& tmp) { write_text_file(tmp, csv_text(table), path.string()); });
}

void write_results_file(const std::filesystem::path& path, const std::vector<Table>& tables,
                        const std::map<std::string, ScalarResult>& scalars, const Provenance& provenance) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    write_results_to(tmp, path.string(), tables, scalars, provenance);
  });
}

void write_results_and_csvs(const std::filesystem::path& path, const std::vector<Table>& tables,
                            const std::map<std::string, ScalarResult>& scalars, const Provenance& provenance,
                            const std::vector<std::filesystem::path>& csv_paths) {
  if (csv_paths.size() != tables.size()) throw std::logic_error("write_results_and_csvs: one CSV path per table");
  std::vector<std::filesystem::path> all{path};
  all.insert(all.end(), csv_paths.begin(), csv_paths.end());
  write_all_atomically(all, [&](std::size_t i, const std::filesystem::path& tmp) {
    if (i == 0)
      write_results_to(tmp, path.string(), tables, scalars, provenance);
    else
      write_text_file(tmp, csv_text(tables[i - 1]), csv_paths[i - 1].string());
  });
}

}  // namespace edbd::io
