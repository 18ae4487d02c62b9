#pragma once
// Small RAII layer over the HDF5 C API (serial HDF5 1.10). Every failure becomes an IoError with one
// line naming the file and the object, e.g.
//   "state.h5: dataset /particles/position: unreadable (truncated or corrupt file?)".
// HDF5's own automatic error-stack printing is switched off (silence_hdf5_errors()).
#include <hdf5.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace edbd::io {

// Every I/O failure of the edbd file formats: one line, file name first.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Turns off HDF5's printing of its error stack to stderr (idempotent; called by every open).
// HDF5's exit handler is never installed (H5dont_atexit, at static initialisation): HDF5 1.10 frees
// a file whose close failed (e.g. on a full disk) but keeps its id, and its exit handler then closes
// that file again and crashes (SIGSEGV in H5F__close_cb <- H5_term_library). Every file of edbd is
// closed by its owner (FileId), so the handler has nothing to do.
void silence_hdf5_errors();

// The operating system's reason for the HDF5 call that just failed, from HDF5's error stack
// ("errno = 28" of its file driver) as describe_os_error() words it (": No space left on device
// (disk full: the file system of <dir> has 0 bytes free of 512 KiB)"), or "" when the stack names
// none. `file` is
// the file written (its directory is the one whose space is reported).
std::string hdf5_os_error(const std::filesystem::path& file);

// What a failed H5Dread means, from HDF5's error stack: "corrupt data (its Fletcher-32 checksum
// does not match: ...)" or "unreadable (truncated or corrupt file?)".
std::string hdf5_read_failure();

// ": <strerror(err)>", and for a full disk or quota (ENOSPC, EDQUOT) the file system of `file`
// with its free and total bytes.
std::string describe_os_error(int err, const std::filesystem::path& file);

// Owner of one HDF5 id, closed with Close on destruction. Move-only.
template <herr_t (*Close)(hid_t)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  ~Handle() { reset(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  explicit operator bool() const { return valid(); }
  // Closes now; returns false if HDF5 reported an error on close.
  bool reset() {
    bool ok = true;
    if (id_ >= 0) ok = Close(id_) >= 0;
    id_ = H5I_INVALID_HID;
    return ok;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

using FileId = Handle<H5Fclose>;
using GroupId = Handle<H5Gclose>;
using DatasetId = Handle<H5Dclose>;
using DataspaceId = Handle<H5Sclose>;
using DatatypeId = Handle<H5Tclose>;
using AttributeId = Handle<H5Aclose>;
using PropListId = Handle<H5Pclose>;

// HDF5 memory type of a C++ scalar type.
template <class T>
hid_t native_type();
template <> inline hid_t native_type<double>() { return H5T_NATIVE_DOUBLE; }
template <> inline hid_t native_type<int32_t>() { return H5T_NATIVE_INT32; }
template <> inline hid_t native_type<uint32_t>() { return H5T_NATIVE_UINT32; }
template <> inline hid_t native_type<int64_t>() { return H5T_NATIVE_INT64; }
template <> inline hid_t native_type<uint64_t>() { return H5T_NATIVE_UINT64; }

// "[10][3]"
std::string shape_string(const std::vector<hsize_t>& dims);

// An open HDF5 file together with the name used in error messages (normally the path the user
// gave, also when the bytes go to a temporary). Objects are addressed by absolute paths.
class H5File {
 public:
  enum class Mode { read_only, read_write };
  // Creates (truncating) a file at `path`; messages name `display_name`.
  static H5File create(const std::filesystem::path& path, std::string display_name = {});
  // Opens an existing file; "not an HDF5 file or truncated" for anything HDF5 cannot open.
  static H5File open(const std::filesystem::path& path, Mode mode = Mode::read_only,
                     std::string display_name = {});

  hid_t id() const { return file_.get(); }
  const std::string& name() const { return name_; }
  const std::filesystem::path& path() const { return path_; }  // the file on disk
  bool writable() const { return writable_; }
  void flush() const;  // H5Fflush of the whole file
  void close();        // closes and reports errors (the destructor closes silently)

  // Throws IoError("<file>: <object>: <what>").
  [[noreturn]] void fail(const std::string& object, const std::string& what) const;
  [[noreturn]] void fail(const std::string& what) const;
  // For a failed write, flush or close: fail(object, what + hdf5_os_error(path())), where `what`
  // is e.g. "cannot write"; "(disk full?)" is appended when HDF5 names no reason.
  [[noreturn]] void fail_write(const std::string& object, const std::string& what) const;
  [[noreturn]] void fail_write(const std::string& what) const;

  bool exists(const std::string& path) const;  // every link on the path exists
  GroupId create_group(const std::string& path) const;
  GroupId open_group(const std::string& path) const;
  DatasetId open_dataset(const std::string& path) const;
  std::vector<hsize_t> shape(const std::string& dataset) const;
  std::vector<std::string> members(const std::string& group) const;  // link names, by name
  bool is_group(const std::string& path) const;

  // Attributes of the object at `object` (a group or dataset path).
  bool has_attribute(const std::string& object, const std::string& name) const;
  template <class T> void write_attribute(const std::string& object, const std::string& name, T value) const;
  template <class T> void write_attribute(const std::string& object, const std::string& name,
                                          std::span<const T> values) const;
  // Variable-length UTF-8 strings (what h5py and MDAnalysis read as str).
  void write_string_attribute(const std::string& object, const std::string& name, const std::string& value) const;
  void write_string_attribute(const std::string& object, const std::string& name,
                              const std::vector<std::string>& values) const;
  template <class T> T read_attribute(const std::string& object, const std::string& name) const;
  template <class T> std::vector<T> read_attribute_array(const std::string& object, const std::string& name) const;
  // Reads fixed- or variable-length string attributes (scalar or one-element).
  std::string read_string_attribute(const std::string& object, const std::string& name) const;
  std::vector<std::string> read_string_array_attribute(const std::string& object, const std::string& name) const;

  // Fixed-size datasets; arrays are chunked with a Fletcher-32 checksum (scalars, strings and
  // empty arrays are contiguous). dims may contain zeros.
  template <class T> void write_dataset(const std::string& path, const T* data, const std::vector<hsize_t>& dims) const;
  void write_string_dataset(const std::string& path, const std::string& value) const;
  std::string read_string_dataset(const std::string& path) const;
  // Reads a dataset whose shape must be exactly `expected`, with a clear message otherwise.
  template <class T> std::vector<T> read_dataset(const std::string& path, const std::vector<hsize_t>& expected) const;
  // Reads a whole dataset of any shape; `dims` receives the shape.
  template <class T> std::vector<T> read_dataset_any(const std::string& path, std::vector<hsize_t>& dims) const;

 private:
  H5File(FileId file, std::string name, std::filesystem::path path, bool writable)
      : file_(std::move(file)), name_(std::move(name)), path_(std::move(path)), writable_(writable) {}
  AttributeId open_attribute(const std::string& object, const std::string& name) const;
  void write_attribute_raw(const std::string& object, const std::string& name, hid_t type,
                           const std::vector<hsize_t>& dims, const void* data) const;
  void read_attribute_raw(const std::string& object, const std::string& name, hid_t type,
                          std::size_t count, void* data, bool integer) const;
  void write_dataset_raw(const std::string& path, hid_t type, const std::vector<hsize_t>& dims,
                         const void* data) const;
  void read_dataset_raw(const std::string& path, hid_t type, bool integer, std::vector<hsize_t>& dims,
                        const std::vector<hsize_t>* expected, std::vector<char>& buffer,
                        std::size_t element_size) const;

  FileId file_;
  std::string name_;
  std::filesystem::path path_;
  bool writable_ = false;
};

// Scalar (rank-0) and one-dimensional double datasets, e.g. for /observables.
void write_scalar(const H5File& file, const std::string& path, double value);
void write_array(const H5File& file, const std::string& path, std::span<const double> values);
double read_scalar(const H5File& file, const std::string& path);
std::vector<double> read_array(const H5File& file, const std::string& path);

// A dataset extendible along its first dimension (frames), chunked with a Fletcher-32 checksum,
// for time series.
class ExtendibleDataset {
 public:
  ExtendibleDataset() = default;
  // Creates `path` with shape [0][inner...] of memory type `type`.
  static ExtendibleDataset create(const H5File& file, const std::string& path, hid_t type,
                                  std::vector<hsize_t> inner, hsize_t chunk_frames);
  // Opens an existing one; its inner shape must equal `inner`.
  static ExtendibleDataset open(const H5File& file, const std::string& path, hid_t type,
                                std::vector<hsize_t> inner);

  hsize_t frames() const { return frames_; }
  const std::string& path() const { return path_; }
  void append(const void* data);  // one frame of product(inner) elements of the memory type
  void resize(hsize_t frames);    // truncate (or extend)

 private:
  const H5File* file_ = nullptr;
  std::string path_;
  DatasetId dataset_;
  hid_t type_ = H5I_INVALID_HID;
  std::vector<hsize_t> inner_;
  hsize_t frames_ = 0;
};

// ---- template definitions ----

template <class T>
void H5File::write_attribute(const std::string& object, const std::string& name, T value) const {
  write_attribute_raw(object, name, native_type<T>(), {}, &value);
}
template <class T>
void H5File::write_attribute(const std::string& object, const std::string& name, std::span<const T> values) const {
  write_attribute_raw(object, name, native_type<T>(), {values.size()}, values.data());
}
template <class T>
T H5File::read_attribute(const std::string& object, const std::string& name) const {
  T value{};
  read_attribute_raw(object, name, native_type<T>(), 1, &value, !std::is_floating_point_v<T>);
  return value;
}
template <class T>
std::vector<T> H5File::read_attribute_array(const std::string& object, const std::string& name) const {
  AttributeId attr = open_attribute(object, name);
  DataspaceId space(H5Aget_space(attr.get()));
  const hssize_t n = space ? H5Sget_simple_extent_npoints(space.get()) : -1;
  if (n < 0) fail(object, "attribute '" + name + "' unreadable");
  std::vector<T> values(static_cast<std::size_t>(n));
  if (n > 0)
    read_attribute_raw(object, name, native_type<T>(), values.size(), values.data(), !std::is_floating_point_v<T>);
  return values;
}
template <class T>
void H5File::write_dataset(const std::string& path, const T* data, const std::vector<hsize_t>& dims) const {
  write_dataset_raw(path, native_type<T>(), dims, data);
}
template <class T>
std::vector<T> H5File::read_dataset(const std::string& path, const std::vector<hsize_t>& expected) const {
  std::vector<char> buffer;
  std::vector<hsize_t> dims;
  read_dataset_raw(path, native_type<T>(), !std::is_floating_point_v<T>, dims, &expected, buffer, sizeof(T));
  std::vector<T> values(buffer.size() / sizeof(T));
  if (!buffer.empty()) std::memcpy(values.data(), buffer.data(), buffer.size());
  return values;
}
template <class T>
std::vector<T> H5File::read_dataset_any(const std::string& path, std::vector<hsize_t>& dims) const {
  std::vector<char> buffer;
  read_dataset_raw(path, native_type<T>(), !std::is_floating_point_v<T>, dims, nullptr, buffer, sizeof(T));
  std::vector<T> values(buffer.size() / sizeof(T));
  if (!buffer.empty()) std::memcpy(values.data(), buffer.data(), buffer.size());
  return values;
}

}  // namespace edbd::io
