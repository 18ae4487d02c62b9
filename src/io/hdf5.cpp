#include "io/hdf5.hpp"

#include <sys/statvfs.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <numeric>

#include "base/number_text.hpp"

namespace edbd::io {

namespace {

std::string object_label(const std::string& kind, const std::string& path) { return kind + " " + path; }

DataspaceId make_space(const std::vector<hsize_t>& dims) {
  if (dims.empty()) return DataspaceId(H5Screate(H5S_SCALAR));
  return DataspaceId(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
}

DatatypeId vlen_string_type() {
  DatatypeId t(H5Tcopy(H5T_C_S1));
  if (t) {
    H5Tset_size(t.get(), H5T_VARIABLE);
    H5Tset_cset(t.get(), H5T_CSET_UTF8);
  }
  return t;
}

std::vector<hsize_t> space_dims(hid_t space) {
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank <= 0) return {};
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

hsize_t product(const std::vector<hsize_t>& dims) {
  return std::accumulate(dims.begin(), dims.end(), hsize_t{1}, [](hsize_t a, hsize_t b) { return a * b; });
}

herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

// See silence_hdf5_errors(): before any other HDF5 call, so at static initialisation of this library.
const bool no_hdf5_exit_handler = [] {
  H5dont_atexit();
  return true;
}();

// The first "errno = <n>" in the descriptions of HDF5's current error stack (its file drivers
// report failed system calls so), or 0.
herr_t find_errno(unsigned, const H5E_error2_t* error, void* data) {
  int& found = *static_cast<int*>(data);
  if (found != 0 || error == nullptr || error->desc == nullptr) return 0;
  const char* at = std::strstr(error->desc, "errno = ");
  int value = 0;
  if (at != nullptr && std::sscanf(at, "errno = %d", &value) == 1 && value > 0) found = value;
  return 0;
}

// True if HDF5's current error stack reports a failed checksum (Fletcher-32 of a chunk, or of a
// metadata block).
herr_t find_checksum(unsigned, const H5E_error2_t* error, void* data) {
  if (error != nullptr && error->desc != nullptr &&
      (std::strstr(error->desc, "checksum") != nullptr || std::strstr(error->desc, "Fletcher") != nullptr))
    *static_cast<bool*>(data) = true;
  return 0;
}

// What a failed read says: a checksum mismatch is corruption, anything else perhaps truncation.
std::string read_failure() {
  bool checksum = false;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, find_checksum, &checksum);
  return checksum ? "corrupt data (its Fletcher-32 checksum does not match: the file was damaged)"
                  : "unreadable (truncated or corrupt file?)";
}

PropListId file_access_list() {
  PropListId fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  // Keep HDF5's locking where the file system supports it, but do not fail where it does not.
  H5Pset_file_locking(fapl.get(), true, true);
  return fapl;
}

}  // namespace

std::string hdf5_read_failure() { return read_failure(); }

void silence_hdf5_errors() {
  (void)no_hdf5_exit_handler;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

std::string describe_os_error(int err, const std::filesystem::path& file) {
  std::string text = std::string(": ") + std::strerror(err);
  if (err != ENOSPC && err != EDQUOT) return text;
  std::filesystem::path dir = file.parent_path();
  if (dir.empty()) dir = ".";
  struct statvfs fs {};
  if (::statvfs(dir.c_str(), &fs) == 0) {
    const unsigned long long unit = fs.f_frsize ? fs.f_frsize : fs.f_bsize;
    text += " (disk full: the file system of " + dir.string() + " has " + byte_text(double(fs.f_bavail) * double(unit)) +
            " free of " + byte_text(double(fs.f_blocks) * double(unit)) + ")";
  } else {
    text += " (disk full: the file system of " + dir.string() + ")";
  }
  return text;
}

std::string hdf5_os_error(const std::filesystem::path& file) {
  int err = 0;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, find_errno, &err);
  return err != 0 ? describe_os_error(err, file) : std::string();
}

std::string shape_string(const std::vector<hsize_t>& dims) {
  if (dims.empty()) return "scalar";
  std::string s;
  for (hsize_t d : dims) {
    s += '[';
    s += std::to_string(d);
    s += ']';
  }
  return s;
}

H5File H5File::create(const std::filesystem::path& path, std::string display_name) {
  silence_hdf5_errors();
  if (display_name.empty()) display_name = path.string();
  PropListId fapl = file_access_list();
  FileId id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()));
  if (!id) throw IoError(display_name + ": cannot create HDF5 file" + hdf5_os_error(path));
  return H5File(std::move(id), std::move(display_name), path, true);
}

H5File H5File::open(const std::filesystem::path& path, Mode mode, std::string display_name) {
  silence_hdf5_errors();
  if (display_name.empty()) display_name = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(display_name + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw IoError(display_name + ": is a directory, not a file");
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw IoError(display_name + ": not an HDF5 file (or truncated or corrupt)");
  PropListId fapl = file_access_list();
  const unsigned flags = mode == Mode::read_write ? H5F_ACC_RDWR : H5F_ACC_RDONLY;
  FileId id(H5Fopen(path.c_str(), flags, fapl.get()));
  if (!id) {
    if (mode == Mode::read_write && H5Fis_hdf5(path.c_str()) > 0) {
      // Readable but not writable? Report the more useful of the two.
      FileId probe(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()));
      if (probe) throw IoError(display_name + ": cannot open for writing (read-only or locked by another process?)");
    }
    throw IoError(display_name + ": not an HDF5 file or truncated (cannot open)");
  }
  return H5File(std::move(id), std::move(display_name), path, mode == Mode::read_write);
}

void H5File::flush() const {
  if (H5Fflush(file_.get(), H5F_SCOPE_GLOBAL) < 0) fail_write("cannot flush to disk");
}

void H5File::close() {
  if (!file_) return;
  if (!file_.reset()) fail_write("error while closing");
}

void H5File::fail(const std::string& object, const std::string& what) const {
  throw IoError(name_ + ": " + object + ": " + what);
}
void H5File::fail(const std::string& what) const { throw IoError(name_ + ": " + what); }

void H5File::fail_write(const std::string& object, const std::string& what) const {
  const std::string cause = hdf5_os_error(path_);
  fail(object, what + (cause.empty() ? std::string(" (disk full?)") : cause));
}
void H5File::fail_write(const std::string& what) const {
  const std::string cause = hdf5_os_error(path_);
  fail(what + (cause.empty() ? std::string(" (disk full?)") : cause));
}

bool H5File::exists(const std::string& path) const {
  if (path.empty() || path == "/") return true;
  std::size_t pos = 0;
  while (true) {
    pos = path.find('/', pos + 1);
    const std::string prefix = path.substr(0, pos);
    if (!prefix.empty() && prefix != "/") {
      if (H5Lexists(file_.get(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    if (pos == std::string::npos) return true;
  }
}

bool H5File::is_group(const std::string& path) const {
  if (!exists(path)) return false;
  hid_t obj = H5Oopen(file_.get(), path.c_str(), H5P_DEFAULT);
  if (obj < 0) return false;
  const bool group = H5Iget_type(obj) == H5I_GROUP;
  H5Oclose(obj);
  return group;
}

GroupId H5File::create_group(const std::string& path) const {
  GroupId g(H5Gcreate2(file_.get(), path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!g) fail(object_label("group", path), "cannot create" + hdf5_os_error(path_));
  return g;
}

GroupId H5File::open_group(const std::string& path) const {
  if (!exists(path)) fail(object_label("group", path), "missing");
  GroupId g(H5Gopen2(file_.get(), path.c_str(), H5P_DEFAULT));
  if (!g) fail(object_label("group", path), "unreadable (not a group, or truncated or corrupt file?)");
  return g;
}

DatasetId H5File::open_dataset(const std::string& path) const {
  if (!exists(path)) fail(object_label("dataset", path), "missing");
  DatasetId d(H5Dopen2(file_.get(), path.c_str(), H5P_DEFAULT));
  if (!d) fail(object_label("dataset", path), "unreadable (not a dataset, or truncated or corrupt file?)");
  return d;
}

std::vector<hsize_t> H5File::shape(const std::string& dataset) const {
  DatasetId d = open_dataset(dataset);
  DataspaceId space(H5Dget_space(d.get()));
  if (!space) fail(object_label("dataset", dataset), "unreadable (truncated or corrupt file?)");
  return space_dims(space.get());
}

std::vector<std::string> H5File::members(const std::string& group) const {
  GroupId g = open_group(group);
  std::vector<std::string> names;
  hsize_t index = 0;
  if (H5Literate(g.get(), H5_INDEX_NAME, H5_ITER_INC, &index, collect_name, &names) < 0)
    fail(object_label("group", group), "unreadable (truncated or corrupt file?)");
  return names;
}

bool H5File::has_attribute(const std::string& object, const std::string& name) const {
  if (!exists(object)) return false;
  return H5Aexists_by_name(file_.get(), object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

AttributeId H5File::open_attribute(const std::string& object, const std::string& name) const {
  if (!exists(object)) fail(object, "missing");
  if (!has_attribute(object, name)) fail(object, "missing attribute '" + name + "'");
  AttributeId a(H5Aopen_by_name(file_.get(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  if (!a) fail(object, "attribute '" + name + "' unreadable (truncated or corrupt file?)");
  return a;
}

void H5File::write_attribute_raw(const std::string& object, const std::string& name, hid_t type,
                                 const std::vector<hsize_t>& dims, const void* data) const {
  if (has_attribute(object, name)) H5Adelete_by_name(file_.get(), object.c_str(), name.c_str(), H5P_DEFAULT);
  DataspaceId space = make_space(dims);
  AttributeId a(H5Acreate_by_name(file_.get(), object.c_str(), name.c_str(), type, space.get(), H5P_DEFAULT,
                                  H5P_DEFAULT, H5P_DEFAULT));
  if (!a) fail(object, "cannot create attribute '" + name + "'" + hdf5_os_error(path_));
  if (H5Awrite(a.get(), type, data) < 0) fail_write(object, "cannot write attribute '" + name + "'");
}

void H5File::read_attribute_raw(const std::string& object, const std::string& name, hid_t type,
                                std::size_t count, void* data, bool integer) const {
  AttributeId a = open_attribute(object, name);
  DatatypeId ftype(H5Aget_type(a.get()));
  const H5T_class_t cls = ftype ? H5Tget_class(ftype.get()) : H5T_NO_CLASS;
  if (cls != (integer ? H5T_INTEGER : H5T_FLOAT))
    fail(object, "attribute '" + name + "' has the wrong type (expected " +
                     (integer ? "an integer" : "a floating-point number") + ")");
  DataspaceId space(H5Aget_space(a.get()));
  const hssize_t n = space ? H5Sget_simple_extent_npoints(space.get()) : -1;
  if (n != static_cast<hssize_t>(count))
    fail(object, "attribute '" + name + "' has " + std::to_string(n) + " values, expected " + std::to_string(count));
  if (H5Aread(a.get(), type, data) < 0) fail(object, "attribute '" + name + "' unreadable (truncated or corrupt file?)");
}

void H5File::write_string_attribute(const std::string& object, const std::string& name,
                                    const std::string& value) const {
  DatatypeId t = vlen_string_type();
  const char* p = value.c_str();
  write_attribute_raw(object, name, t.get(), {}, &p);
}

void H5File::write_string_attribute(const std::string& object, const std::string& name,
                                    const std::vector<std::string>& values) const {
  DatatypeId t = vlen_string_type();
  std::vector<const char*> p;
  for (const auto& v : values) p.push_back(v.c_str());
  write_attribute_raw(object, name, t.get(), {values.size()}, p.data());
}

std::vector<std::string> H5File::read_string_array_attribute(const std::string& object, const std::string& name) const {
  AttributeId a = open_attribute(object, name);
  DatatypeId ftype(H5Aget_type(a.get()));
  if (!ftype || H5Tget_class(ftype.get()) != H5T_STRING)
    fail(object, "attribute '" + name + "' has the wrong type (expected a string)");
  DataspaceId space(H5Aget_space(a.get()));
  const hssize_t n = space ? H5Sget_simple_extent_npoints(space.get()) : -1;
  if (n < 0) fail(object, "attribute '" + name + "' unreadable (truncated or corrupt file?)");
  std::vector<std::string> out;
  if (H5Tis_variable_str(ftype.get()) > 0) {
    DatatypeId mtype = vlen_string_type();
    std::vector<char*> p(static_cast<std::size_t>(n), nullptr);
    if (n > 0 && H5Aread(a.get(), mtype.get(), p.data()) < 0)
      fail(object, "attribute '" + name + "' unreadable (truncated or corrupt file?)");
    for (char* s : p) {
      out.emplace_back(s ? s : "");
      if (s) H5free_memory(s);
    }
  } else {
    const std::size_t size = H5Tget_size(ftype.get());
    DatatypeId mtype(H5Tcopy(H5T_C_S1));
    H5Tset_size(mtype.get(), size);
    std::vector<char> buf(size * static_cast<std::size_t>(n) + 1, '\0');
    if (n > 0 && H5Aread(a.get(), mtype.get(), buf.data()) < 0)
      fail(object, "attribute '" + name + "' unreadable (truncated or corrupt file?)");
    for (hssize_t i = 0; i < n; ++i) {
      const char* s = buf.data() + static_cast<std::size_t>(i) * size;
      out.emplace_back(s, strnlen(s, size));
    }
  }
  return out;
}

std::string H5File::read_string_attribute(const std::string& object, const std::string& name) const {
  std::vector<std::string> v = read_string_array_attribute(object, name);
  if (v.size() != 1) fail(object, "attribute '" + name + "' should hold one string, holds " + std::to_string(v.size()));
  return v.front();
}

void H5File::write_dataset_raw(const std::string& path, hid_t type, const std::vector<hsize_t>& dims,
                               const void* data) const {
  const std::string label = object_label("dataset", path);
  if (exists(path) && H5Ldelete(file_.get(), path.c_str(), H5P_DEFAULT) < 0) fail(label, "cannot replace");
  DataspaceId space = make_space(dims);
  // Arrays carry HDF5's Fletcher-32 checksum, which needs chunks: one chunk of at most about 1 MiB
  // rows (scalars, empty arrays and strings stay contiguous, without a checksum).
  PropListId dcpl(H5Pcreate(H5P_DATASET_CREATE));
  if (!dims.empty() && product(dims) > 0 && H5Tis_variable_str(type) <= 0) {
    std::vector<hsize_t> chunk = dims;
    const hsize_t row = product(dims) / dims[0] * H5Tget_size(type);
    chunk[0] = std::clamp<hsize_t>((hsize_t{1} << 20) / std::max<hsize_t>(row, 1), 1, dims[0]);
    H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
    H5Pset_fletcher32(dcpl.get());
  }
  DatasetId d(H5Dcreate2(file_.get(), path.c_str(), type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  if (!d) fail(label, "cannot create" + hdf5_os_error(path_));
  if (product(dims) > 0 && H5Dwrite(d.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail_write(label, "cannot write");
}

void H5File::read_dataset_raw(const std::string& path, hid_t type, bool integer, std::vector<hsize_t>& dims,
                              const std::vector<hsize_t>* expected, std::vector<char>& buffer,
                              std::size_t element_size) const {
  const std::string label = object_label("dataset", path);
  DatasetId d = open_dataset(path);
  DatatypeId ftype(H5Dget_type(d.get()));
  const H5T_class_t cls = ftype ? H5Tget_class(ftype.get()) : H5T_NO_CLASS;
  if (cls != (integer ? H5T_INTEGER : H5T_FLOAT))
    fail(label, std::string("wrong type (expected ") + (integer ? "integers" : "floating-point numbers") + ")");
  DataspaceId space(H5Dget_space(d.get()));
  if (!space) fail(label, "unreadable (truncated or corrupt file?)");
  dims = space_dims(space.get());
  if (expected && dims != *expected)
    fail(label, "shape " + shape_string(dims) + ", expected " + shape_string(*expected));
  const hsize_t n = product(dims);
  buffer.assign(static_cast<std::size_t>(n) * element_size, '\0');
  if (n > 0 && H5Dread(d.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()) < 0) fail(label, read_failure());
}

void H5File::write_string_dataset(const std::string& path, const std::string& value) const {
  DatatypeId t = vlen_string_type();
  const char* p = value.c_str();
  write_dataset_raw(path, t.get(), {}, &p);
}

std::string H5File::read_string_dataset(const std::string& path) const {
  const std::string label = object_label("dataset", path);
  DatasetId d = open_dataset(path);
  DatatypeId ftype(H5Dget_type(d.get()));
  if (!ftype || H5Tget_class(ftype.get()) != H5T_STRING) fail(label, "wrong type (expected a string)");
  DataspaceId space(H5Dget_space(d.get()));
  if (!space || H5Sget_simple_extent_npoints(space.get()) != 1) fail(label, "should hold one string");
  if (H5Tis_variable_str(ftype.get()) > 0) {
    DatatypeId mtype = vlen_string_type();
    char* p = nullptr;
    if (H5Dread(d.get(), mtype.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) < 0)
      fail(label, "unreadable (truncated or corrupt file?)");
    std::string s = p ? p : "";
    if (p) H5free_memory(p);
    return s;
  }
  const std::size_t size = H5Tget_size(ftype.get());
  DatatypeId mtype(H5Tcopy(H5T_C_S1));
  H5Tset_size(mtype.get(), size);
  std::vector<char> buf(size + 1, '\0');
  if (H5Dread(d.get(), mtype.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
    fail(label, "unreadable (truncated or corrupt file?)");
  return std::string(buf.data(), strnlen(buf.data(), size));
}

void write_scalar(const H5File& file, const std::string& path, double value) {
  file.write_dataset<double>(path, &value, {});
}
void write_array(const H5File& file, const std::string& path, std::span<const double> values) {
  file.write_dataset<double>(path, values.data(), {values.size()});
}
double read_scalar(const H5File& file, const std::string& path) {
  return file.read_dataset<double>(path, {}).front();
}
std::vector<double> read_array(const H5File& file, const std::string& path) {
  std::vector<hsize_t> dims;
  std::vector<double> v = file.read_dataset_any<double>(path, dims);
  if (dims.size() != 1) file.fail("dataset " + path, "shape " + shape_string(dims) + ", expected one dimension");
  return v;
}

// ---- ExtendibleDataset ----

ExtendibleDataset ExtendibleDataset::create(const H5File& file, const std::string& path, hid_t type,
                                            std::vector<hsize_t> inner, hsize_t chunk_frames) {
  ExtendibleDataset e;
  e.file_ = &file;
  e.path_ = path;
  e.type_ = type;
  e.inner_ = inner;
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{std::max<hsize_t>(chunk_frames, 1)};
  const std::size_t element = H5Tget_size(type);
  hsize_t inner_count = 1;
  for (hsize_t d : inner) inner_count *= std::max<hsize_t>(d, 1);
  for (std::size_t k = 0; k < inner.size(); ++k) {
    dims.push_back(inner[k]);
    maxdims.push_back(inner[k]);
    chunk.push_back(std::max<hsize_t>(inner[k], 1));
  }
  // Chunks of at most about 4 MiB: one frame per chunk for particle data, many for scalars.
  const hsize_t max_bytes = hsize_t{4} << 20;
  if (inner_count * element * chunk[0] > max_bytes) chunk[0] = std::max<hsize_t>(1, max_bytes / (inner_count * element));
  if (chunk[0] == 1 && inner.size() >= 1 && inner_count * element > max_bytes) {
    const hsize_t rest = inner_count / std::max<hsize_t>(inner[0], 1);
    chunk[1] = std::max<hsize_t>(1, max_bytes / (rest * element));
  }
  DataspaceId space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()));
  PropListId dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
  H5Pset_fletcher32(dcpl.get());  // a damaged chunk is a read error, not wrong numbers
  e.dataset_ = DatasetId(H5Dcreate2(file.id(), path.c_str(), type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  if (!e.dataset_) file.fail("dataset " + path, "cannot create" + hdf5_os_error(file.path()));
  return e;
}

ExtendibleDataset ExtendibleDataset::open(const H5File& file, const std::string& path, hid_t type,
                                          std::vector<hsize_t> inner) {
  ExtendibleDataset e;
  e.file_ = &file;
  e.path_ = path;
  e.type_ = type;
  e.inner_ = inner;
  e.dataset_ = file.open_dataset(path);
  DataspaceId space(H5Dget_space(e.dataset_.get()));
  if (!space) file.fail("dataset " + path, "unreadable (truncated or corrupt file?)");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0))), maxdims(dims.size());
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), maxdims.data());
  std::vector<hsize_t> expected_inner(dims.size() > 0 ? dims.begin() + 1 : dims.end(), dims.end());
  if (rank != static_cast<int>(inner.size()) + 1 || expected_inner != inner) {
    std::vector<hsize_t> want{0};
    want.insert(want.end(), inner.begin(), inner.end());
    file.fail("dataset " + path, "shape " + shape_string(dims) + ", expected [F]" +
                                     (inner.empty() ? std::string() : shape_string(inner)));
  }
  if (maxdims[0] != H5S_UNLIMITED) file.fail("dataset " + path, "not extendible along frames");
  e.frames_ = dims[0];
  return e;
}

void ExtendibleDataset::append(const void* data) {
  std::vector<hsize_t> dims{frames_ + 1};
  dims.insert(dims.end(), inner_.begin(), inner_.end());
  if (H5Dset_extent(dataset_.get(), dims.data()) < 0) file_->fail_write("dataset " + path_, "cannot extend");
  DataspaceId fspace(H5Dget_space(dataset_.get()));
  std::vector<hsize_t> start(dims.size(), 0), count = dims;
  start[0] = frames_;
  count[0] = 1;
  H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  DataspaceId mspace(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr));
  if (H5Dwrite(dataset_.get(), type_, mspace.get(), fspace.get(), H5P_DEFAULT, data) < 0)
    file_->fail_write("dataset " + path_, "cannot write frame " + std::to_string(frames_));
  ++frames_;
}

void ExtendibleDataset::resize(hsize_t frames) {
  std::vector<hsize_t> dims{frames};
  dims.insert(dims.end(), inner_.begin(), inner_.end());
  if (H5Dset_extent(dataset_.get(), dims.data()) < 0) file_->fail_write("dataset " + path_, "cannot resize");
  frames_ = frames;
}

}  // namespace edbd::io
