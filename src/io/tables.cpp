#include "io/tables.hpp"

#include <fstream>

#include "base/number_text.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5.hpp"

namespace edbd::io {

void write_csv(const std::filesystem::path& path, const Table& table) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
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
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw IoError(path.string() + ": cannot write");
  });
}

void write_results_file(const std::filesystem::path& path, const std::vector<Table>& tables,
                        const std::map<std::string, ScalarResult>& scalars, const Provenance& provenance) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    H5File file = H5File::create(tmp, path.string());
    file.write_string_attribute("/", "format", "edbd-analysis");
    file.write_attribute<int32_t>("/", "schema_version", 1);
    for (const Table& t : tables) {
      file.create_group("/" + t.name);
      for (std::size_t c = 0; c < t.columns.size(); ++c)
        file.write_dataset<double>("/" + t.name + "/" + t.columns[c], t.values[c].data(),
                                   {static_cast<hsize_t>(t.rows())});
    }
    file.create_group("/scalars");
    for (const auto& [name, s] : scalars) {
      file.create_group("/scalars/" + name);
      file.write_attribute<double>("/scalars/" + name, "value", s.value);
      file.write_attribute<double>("/scalars/" + name, "error", s.error);
    }
    write_provenance(file, "/provenance", provenance);
    file.close();
  });
}

}  // namespace edbd::io
