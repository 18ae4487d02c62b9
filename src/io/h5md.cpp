#include "io/h5md.hpp"

#include <algorithm>
#include <cmath>

#include "core/version.hpp"
#include "io/value_checks.hpp"

namespace edbd::io {

namespace {

using Dims = std::vector<hsize_t>;
const std::string traj = "/particles/trajectory";
const std::vector<std::string> standard_observables = {"translational_kinetic_energy", "rotational_kinetic_energy",
                                                       "compressibility_factor"};

// A time-dependent H5MD element: group with value, step and time.
struct Element {
  std::string group;
  ExtendibleDataset value, step, time;
  hsize_t frames() const { return std::min({value.frames(), step.frames(), time.frames()}); }
  void resize(hsize_t f) {
    value.resize(f);
    step.resize(f);
    time.resize(f);
  }
  void append(const void* data, int64_t s, double t) {
    value.append(data);
    step.append(&s);
    time.append(&t);
  }
};

Element create_element(const H5File& f, const std::string& group, hid_t type, Dims inner, hsize_t chunk_frames,
                       const std::string& unit, const std::string& time_unit) {
  f.create_group(group);
  Element e;
  e.group = group;
  e.value = ExtendibleDataset::create(f, group + "/value", type, inner, chunk_frames);
  e.step = ExtendibleDataset::create(f, group + "/step", H5T_NATIVE_INT64, {}, 1024);
  e.time = ExtendibleDataset::create(f, group + "/time", H5T_NATIVE_DOUBLE, {}, 1024);
  if (!unit.empty()) f.write_string_attribute(group + "/value", "unit", unit);
  if (!time_unit.empty()) f.write_string_attribute(group + "/time", "unit", time_unit);
  return e;
}

Element open_element(const H5File& f, const std::string& group, hid_t type, Dims inner) {
  f.open_group(group);
  Element e;
  e.group = group;
  e.value = ExtendibleDataset::open(f, group + "/value", type, inner);
  e.step = ExtendibleDataset::open(f, group + "/step", H5T_NATIVE_INT64, {});
  e.time = ExtendibleDataset::open(f, group + "/time", H5T_NATIVE_DOUBLE, {});
  return e;
}

void check_trajectory_format(const H5File& f) {
  if (!f.has_attribute("/", "format") || !f.exists("/h5md") || !f.exists(traj))
    f.fail("not an edbd H5MD trajectory (no 'format' attribute, /h5md or " + traj + ")");
  const std::string format = f.read_string_attribute("/", "format");
  if (format != trajectory_format) f.fail("format '" + format + "', expected '" + trajectory_format + "'");
  const int64_t version = f.read_attribute<int64_t>("/", "schema_version");
  if (version != trajectory_schema_version)
    f.fail("schema version " + std::to_string(version) + ", this program reads " +
           std::to_string(trajectory_schema_version));
}

std::size_t trajectory_size(const H5File& f) {
  const std::string p = traj + "/position/value";
  const Dims dims = f.shape(p);
  if (dims.size() != 3 || dims[2] != 3 || dims[1] == 0)
    f.fail("dataset " + p, "shape " + shape_string(dims) + ", expected [F][N][3] with N > 0");
  return static_cast<std::size_t>(dims[1]);
}

// Reads frames [first, first + count) of a [F][inner...] dataset.
template <class T>
std::vector<T> read_rows(const H5File& f, const std::string& path, std::size_t first, std::size_t count,
                         const Dims& inner) {
  DatasetId d = f.open_dataset(path);
  DataspaceId fspace(H5Dget_space(d.get()));
  const int rank = fspace ? H5Sget_simple_extent_ndims(fspace.get()) : -1;
  Dims dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(fspace.get(), dims.data(), nullptr);
  Dims want{dims.empty() ? 0 : dims[0]};
  want.insert(want.end(), inner.begin(), inner.end());
  if (dims != want) f.fail("dataset " + path, "shape " + shape_string(dims) + ", expected [F]" + shape_string(inner));
  if (first + count > dims[0]) f.fail("dataset " + path, "no frame " + std::to_string(first + count - 1));
  hsize_t n = count;
  for (hsize_t c : inner) n *= c;
  std::vector<T> out(static_cast<std::size_t>(n));
  if (n == 0) return out;
  Dims start(dims.size(), 0), shape = dims;
  start[0] = first;
  shape[0] = count;
  H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, shape.data(), nullptr);
  DataspaceId mspace(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr));
  if (H5Dread(d.get(), native_type<T>(), mspace.get(), fspace.get(), H5P_DEFAULT, out.data()) < 0)
    f.fail("dataset " + path, hdf5_read_failure());
  return out;
}

// The first `count` frames.
template <class T>
std::vector<T> read_rows(const H5File& f, const std::string& path, std::size_t count, const Dims& inner) {
  return read_rows<T>(f, path, 0, count, inner);
}

// Reads frame `frame` of a [F][inner...] dataset.
template <class T>
std::vector<T> read_frame(const H5File& f, const std::string& path, std::size_t frame, const Dims& inner) {
  return read_rows<T>(f, path, frame, 1, inner);
}

// Reads frame `frame` of an element's value, step and time (a readability check; see
// check_h5md_frames).
void check_element_frame(const H5File& f, const Element& e, hid_t value_type, const Dims& inner, std::size_t frame) {
  if (e.frames() <= frame) f.fail("group " + e.group, "has " + std::to_string(e.frames()) + " frames, needs " +
                                                          std::to_string(frame + 1));
  if (value_type == H5T_NATIVE_INT32)
    (void)read_frame<int32_t>(f, e.group + "/value", frame, inner);
  else
    (void)read_frame<double>(f, e.group + "/value", frame, inner);
  (void)read_frame<int64_t>(f, e.group + "/step", frame, {});
  (void)read_frame<double>(f, e.group + "/time", frame, {});
}

}  // namespace

// ---------------------------------------------------------------------------------------------
struct H5mdWriter::Impl {
  H5File file;
  std::size_t n = 0;
  Element edges, position, image, velocity, orientation;
  std::vector<std::pair<std::string, Element>> observables;  // standard ones first
  std::vector<std::string> extra_names;
  std::size_t frames = 0;

  explicit Impl(H5File f) : file(std::move(f)) {}
  std::vector<Element*> elements() {
    std::vector<Element*> all{&edges, &position, &image, &velocity, &orientation};
    for (auto& [name, e] : observables) all.push_back(&e);
    return all;
  }
  // Frame `frame` of every element reads back (check_h5md_frames).
  void check_frame(std::size_t frame) const {
    const hsize_t N = n;
    check_element_frame(file, edges, H5T_NATIVE_DOUBLE, {3, 3}, frame);
    check_element_frame(file, position, H5T_NATIVE_DOUBLE, {N, 3}, frame);
    check_element_frame(file, image, H5T_NATIVE_INT32, {N, 3}, frame);
    check_element_frame(file, velocity, H5T_NATIVE_DOUBLE, {N, 3}, frame);
    check_element_frame(file, orientation, H5T_NATIVE_DOUBLE, {N, 4}, frame);
    for (const auto& [name, e] : observables) check_element_frame(file, e, H5T_NATIVE_DOUBLE, {}, frame);
  }
};

H5mdWriter::H5mdWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
H5mdWriter::H5mdWriter(H5mdWriter&&) noexcept = default;
H5mdWriter& H5mdWriter::operator=(H5mdWriter&&) noexcept = default;
H5mdWriter::~H5mdWriter() = default;

H5mdWriter::H5mdWriter(const std::filesystem::path& path, const H5mdSetup& setup, std::string display_name) {
  if (display_name.empty()) display_name = path.string();
  const std::size_t n = setup.radius.size();
  if (n == 0) throw IoError(display_name + ": cannot write a trajectory of no particles");
  if (setup.species.size() != n || setup.mass.size() != n)
    throw IoError(display_name + ": species, radius and mass need one entry per particle");
  for (const std::string& name : setup.extra_observables)
    if (name.empty() || name.find('/') != std::string::npos ||
        std::find(standard_observables.begin(), standard_observables.end(), name) != standard_observables.end())
      throw IoError(display_name + ": invalid extra observable name '" + name + "'");

  auto impl = std::make_unique<Impl>(H5File::create(path, display_name));
  const H5File& f = impl->file;
  impl->n = n;
  f.write_string_attribute("/", "format", trajectory_format);
  f.write_attribute<int32_t>("/", "schema_version", trajectory_schema_version);

  f.create_group("/h5md");
  const int32_t h5md_version[2] = {1, 1};
  f.write_attribute<int32_t>("/h5md", "version", std::span<const int32_t>(h5md_version, 2));
  f.create_group("/h5md/author");
  f.write_string_attribute("/h5md/author", "name", setup.author.empty() ? std::string("edbd") : setup.author);
  f.create_group("/h5md/creator");
  f.write_string_attribute("/h5md/creator", "name",
                           setup.provenance.program.empty() ? std::string("edbd") : setup.provenance.program);
  f.write_string_attribute("/h5md/creator", "version",
                           setup.provenance.version.empty() ? std::string(edbd::version) : setup.provenance.version);

  f.create_group("/particles");
  f.create_group(traj);
  f.create_group(traj + "/box");
  f.write_attribute<int32_t>(traj + "/box", "dimension", 3);
  f.write_string_attribute(traj + "/box", "boundary", std::vector<std::string>(3, "periodic"));
  const H5mdUnits& u = setup.units;
  const hsize_t N = n;
  impl->edges = create_element(f, traj + "/box/edges", H5T_NATIVE_DOUBLE, {3, 3}, 64, u.length, u.time);
  impl->position = create_element(f, traj + "/position", H5T_NATIVE_DOUBLE, {N, 3}, 1, u.length, u.time);
  impl->image = create_element(f, traj + "/image", H5T_NATIVE_INT32, {N, 3}, 1, "", u.time);
  impl->velocity = create_element(f, traj + "/velocity", H5T_NATIVE_DOUBLE, {N, 3}, 1, u.velocity, u.time);
  impl->orientation = create_element(f, traj + "/orientation", H5T_NATIVE_DOUBLE, {N, 4}, 1, "", u.time);
  f.write_string_attribute(traj + "/orientation/value", "components", "w x y z");
  f.write_dataset<int32_t>(traj + "/species", setup.species.data(), {N});
  f.write_dataset<double>(traj + "/radius", setup.radius.data(), {N});
  if (!u.length.empty()) f.write_string_attribute(traj + "/radius", "unit", u.length);
  f.write_dataset<double>(traj + "/mass", setup.mass.data(), {N});

  f.create_group("/observables");
  for (const std::string& name : standard_observables)
    impl->observables.emplace_back(
        name, create_element(f, "/observables/" + name, H5T_NATIVE_DOUBLE, {}, 1024,
                             name == "compressibility_factor" ? std::string() : u.energy, u.time));
  f.write_string_attribute("/observables/translational_kinetic_energy", "description",
                           "translational kinetic energy per particle");
  f.write_string_attribute("/observables/rotational_kinetic_energy", "description",
                           "rotational kinetic energy per particle");
  f.write_string_attribute("/observables/compressibility_factor", "description",
                           "compressibility factor Z = beta P / rho");
  std::vector<std::string> extras = setup.extra_observables;
  std::sort(extras.begin(), extras.end());
  for (const std::string& name : extras)
    impl->observables.emplace_back(name, create_element(f, "/observables/" + name, H5T_NATIVE_DOUBLE, {}, 1024, "", u.time));
  impl->extra_names = extras;

  write_provenance(f, "/provenance", setup.provenance);
  f.flush();
  impl_ = std::move(impl);
}

// Opens the elements of a trajectory written by H5mdWriter and checks that its first `keep_frames`
// frames are there and the last of them reads back.
std::unique_ptr<H5mdWriter::Impl> H5mdWriter::open_existing(H5File file, std::size_t keep_frames) {
  auto impl = std::make_unique<Impl>(std::move(file));
  const H5File& f = impl->file;
  check_trajectory_format(f);
  const std::size_t n = trajectory_size(f);
  const hsize_t N = n;
  impl->n = n;
  impl->edges = open_element(f, traj + "/box/edges", H5T_NATIVE_DOUBLE, {3, 3});
  impl->position = open_element(f, traj + "/position", H5T_NATIVE_DOUBLE, {N, 3});
  impl->image = open_element(f, traj + "/image", H5T_NATIVE_INT32, {N, 3});
  impl->velocity = open_element(f, traj + "/velocity", H5T_NATIVE_DOUBLE, {N, 3});
  impl->orientation = open_element(f, traj + "/orientation", H5T_NATIVE_DOUBLE, {N, 4});
  for (const std::string& name : standard_observables)
    impl->observables.emplace_back(name, open_element(f, "/observables/" + name, H5T_NATIVE_DOUBLE, {}));
  for (const std::string& name : f.members("/observables")) {
    if (std::find(standard_observables.begin(), standard_observables.end(), name) != standard_observables.end())
      continue;
    impl->observables.emplace_back(name, open_element(f, "/observables/" + name, H5T_NATIVE_DOUBLE, {}));
    impl->extra_names.push_back(name);
  }
  hsize_t complete = impl->position.frames();
  for (Element* e : impl->elements()) complete = std::min(complete, e->frames());
  if (keep_frames > complete)
    f.fail("has " + std::to_string(complete) + " complete frames, cannot keep " + std::to_string(keep_frames));
  if (keep_frames > 0) impl->check_frame(keep_frames - 1);
  return impl;
}

void H5mdWriter::check_continuable(const std::filesystem::path& path, std::size_t frames) {
  (void)open_existing(H5File::open(path, H5File::Mode::read_only), frames);
}

void check_h5md_frames(const std::filesystem::path& path, std::size_t frames) {
  H5mdWriter::check_continuable(path, frames);
}

H5mdWriter H5mdWriter::reopen(const std::filesystem::path& path, std::size_t keep_frames, std::string display_name) {
  std::unique_ptr<Impl> impl =
      open_existing(H5File::open(path, H5File::Mode::read_write, std::move(display_name)), keep_frames);
  const H5File& f = impl->file;
  for (Element* e : impl->elements()) e->resize(keep_frames);
  impl->frames = keep_frames;
  f.flush();
  return H5mdWriter(std::move(impl));
}

void H5mdWriter::write_frame(const H5mdFrame& fr) {
  if (!impl_) throw IoError("H5mdWriter: write_frame after close");
  Impl& m = *impl_;
  const H5File& f = m.file;
  const std::size_t n = m.n;
  const std::string at = "frame " + std::to_string(m.frames) + ": ";
  if (fr.position.size() != n || fr.image.size() != n || fr.velocity.size() != n || fr.orientation.size() != n)
    f.fail(at + "position, image, velocity and orientation need " + std::to_string(n) + " entries each");
  if (!(fr.box_edge > 0.0) || !std::isfinite(fr.box_edge)) f.fail(at + "box edge must be positive and finite");
  if (!std::isfinite(fr.time)) f.fail(at + "time must be finite");
  if (fr.extra_observables.size() != m.extra_names.size())
    f.fail(at + "expected " + std::to_string(m.extra_names.size()) + " extra observables, got " +
           std::to_string(fr.extra_observables.size()));
  for (const std::string& name : m.extra_names)
    if (!fr.extra_observables.count(name)) f.fail(at + "extra observable '" + name + "' missing");

  const double L = fr.box_edge;
  const double edges[9] = {L, 0, 0, 0, L, 0, 0, 0, L};
  m.edges.append(edges, fr.step, fr.time);
  std::vector<double> buf(4 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) buf[3 * i + k] = fr.position[i][k];
  m.position.append(buf.data(), fr.step, fr.time);
  std::vector<int32_t> img(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) img[3 * i + k] = fr.image[i][k];
  m.image.append(img.data(), fr.step, fr.time);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) buf[3 * i + k] = fr.velocity[i][k];
  m.velocity.append(buf.data(), fr.step, fr.time);
  for (std::size_t i = 0; i < n; ++i) {
    const Quat& q = fr.orientation[i];
    buf[4 * i] = q.w();
    buf[4 * i + 1] = q.x();
    buf[4 * i + 2] = q.y();
    buf[4 * i + 3] = q.z();
  }
  m.orientation.append(buf.data(), fr.step, fr.time);
  for (auto& [name, e] : m.observables) {
    double v;
    if (name == "translational_kinetic_energy") v = fr.translational_kinetic_energy;
    else if (name == "rotational_kinetic_energy") v = fr.rotational_kinetic_energy;
    else if (name == "compressibility_factor") v = fr.compressibility_factor;
    else v = fr.extra_observables.at(name);
    e.append(&v, fr.step, fr.time);
  }
  ++m.frames;
  f.flush();
}

std::size_t H5mdWriter::frames() const { return impl_ ? impl_->frames : 0; }
std::size_t H5mdWriter::size() const { return impl_ ? impl_->n : 0; }

void H5mdWriter::close() {
  if (!impl_) return;
  std::unique_ptr<Impl> impl = std::move(impl_);
  impl->edges = {};
  impl->position = {};
  impl->image = {};
  impl->velocity = {};
  impl->orientation = {};
  impl->observables.clear();
  impl->file.close();
}

// ---------------------------------------------------------------------------------------------
struct H5mdReader::Impl {
  H5File file;
  std::size_t n = 0, frames = 0;
  std::vector<double> times, edges;
  std::vector<int64_t> steps;
  std::vector<int32_t> species;
  std::vector<double> radius, mass;
  explicit Impl(H5File f) : file(std::move(f)) {}
};

H5mdReader::H5mdReader(H5mdReader&&) noexcept = default;
H5mdReader& H5mdReader::operator=(H5mdReader&&) noexcept = default;
H5mdReader::~H5mdReader() = default;

H5mdReader::H5mdReader(const std::filesystem::path& path) : H5mdReader(path, ~std::size_t{0}) {}

H5mdReader::H5mdReader(const std::filesystem::path& path, std::size_t max_frames)
    : impl_(std::make_unique<Impl>(H5File::open(path, H5File::Mode::read_only))) {
  Impl& m = *impl_;
  const H5File& f = m.file;
  check_trajectory_format(f);
  m.n = trajectory_size(f);
  const hsize_t N = m.n;
  hsize_t complete = ~hsize_t{0};
  auto count = [&](const std::string& group, const Dims& inner) {
    const Element e = open_element(f, group, native_type<double>(), inner);
    complete = std::min(complete, e.frames());
  };
  count(traj + "/box/edges", {3, 3});
  count(traj + "/position", {N, 3});
  {
    const Element e = open_element(f, traj + "/image", H5T_NATIVE_INT32, {N, 3});
    complete = std::min(complete, e.frames());
  }
  count(traj + "/velocity", {N, 3});
  count(traj + "/orientation", {N, 4});
  for (const std::string& name : f.members("/observables")) count("/observables/" + name, {});
  m.frames = std::min(static_cast<std::size_t>(complete), max_frames);
  m.times = read_rows<double>(f, traj + "/position/time", m.frames, {});
  m.steps = read_rows<int64_t>(f, traj + "/position/step", m.frames, {});
  m.edges = read_rows<double>(f, traj + "/box/edges/value", m.frames, {3, 3});
  for (std::size_t k = 0; k < m.frames; ++k) {
    const std::string at = "frame " + std::to_string(k) + ": ";
    if (!std::isfinite(m.times[k])) f.fail("dataset " + traj + "/position/time", at + "time is not finite");
    if (k > 0 && m.times[k] < m.times[k - 1])
      f.fail("dataset " + traj + "/position/time", at + "time " + format_real(m.times[k]) + " before the previous frame's");
    const double L = m.edges[9 * k];
    if (!(L > 0.0) || !std::isfinite(L))
      f.fail("dataset " + traj + "/box/edges/value", at + "box edge " + format_real(L) + " is not positive and finite");
  }
  m.species = f.read_dataset<int32_t>(traj + "/species", {N});
  m.radius = f.read_dataset<double>(traj + "/radius", {N});
  m.mass = f.read_dataset<double>(traj + "/mass", {N});
}

std::size_t H5mdReader::frames() const { return impl_->frames; }
std::size_t H5mdReader::size() const { return impl_->n; }
const std::vector<double>& H5mdReader::times() const { return impl_->times; }
const std::vector<int64_t>& H5mdReader::steps() const { return impl_->steps; }
const std::vector<int32_t>& H5mdReader::species() const { return impl_->species; }
const std::vector<double>& H5mdReader::radius() const { return impl_->radius; }
const std::vector<double>& H5mdReader::mass() const { return impl_->mass; }

double H5mdReader::box_edge(std::size_t frame) const {
  if (frame >= impl_->frames) impl_->file.fail("dataset " + traj + "/box/edges/value", "no frame " + std::to_string(frame));
  return impl_->edges[9 * frame];
}

static std::vector<Vec3> to_vec3(const std::vector<double>& flat) {
  std::vector<Vec3> out(flat.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return out;
}

// Rejects the first implausible value of a frame (io/value_checks.hpp).
template <class T, class Check>
void check_values(const H5File& f, const std::string& dataset, std::size_t frame, const std::vector<T>& values,
                  Check&& check) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::string problem = check(values[i]);
    if (!problem.empty())
      f.fail("dataset " + dataset, "frame " + std::to_string(frame) + ", particle " + std::to_string(i) + ": " +
                                       problem + " (damaged file?)");
  }
}

std::vector<Vec3> H5mdReader::positions(std::size_t frame) const {
  const std::string dataset = traj + "/position/value";
  if (frame >= impl_->frames) impl_->file.fail("dataset " + dataset, "no frame " + std::to_string(frame));
  std::vector<Vec3> r = to_vec3(read_frame<double>(impl_->file, dataset, frame, {impl_->n, 3}));
  const double L = box_edge(frame);
  check_values(impl_->file, dataset, frame, r, [&](const Vec3& x) { return implausible_position(x, L); });
  return r;
}

std::vector<std::array<int32_t, 3>> H5mdReader::images(std::size_t frame) const {
  if (frame >= impl_->frames) impl_->file.fail("dataset " + traj + "/image/value", "no frame " + std::to_string(frame));
  const std::vector<int32_t> flat = read_frame<int32_t>(impl_->file, traj + "/image/value", frame, {impl_->n, 3});
  std::vector<std::array<int32_t, 3>> out(impl_->n);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
  return out;
}

std::vector<Vec3> H5mdReader::unwrapped_positions(std::size_t frame) const {
  std::vector<Vec3> r = positions(frame);
  const std::vector<std::array<int32_t, 3>> img = images(frame);
  const double L = box_edge(frame);
  for (std::size_t i = 0; i < r.size(); ++i)
    for (int k = 0; k < 3; ++k) r[i][k] += img[i][k] * L;
  return r;
}

std::vector<Vec3> H5mdReader::velocities(std::size_t frame) const {
  if (frame >= impl_->frames) impl_->file.fail("dataset " + traj + "/velocity/value", "no frame " + std::to_string(frame));
  std::vector<Vec3> v = to_vec3(read_frame<double>(impl_->file, traj + "/velocity/value", frame, {impl_->n, 3}));
  check_values(impl_->file, traj + "/velocity/value", frame, v,
               [](const Vec3& x) { return implausible_vector(x, "velocity"); });
  return v;
}

std::vector<Quat> H5mdReader::orientations(std::size_t frame) const {
  if (frame >= impl_->frames)
    impl_->file.fail("dataset " + traj + "/orientation/value", "no frame " + std::to_string(frame));
  const std::vector<double> q = read_frame<double>(impl_->file, traj + "/orientation/value", frame, {impl_->n, 4});
  std::vector<Quat> out(impl_->n);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Quat(q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]);
  check_values(impl_->file, traj + "/orientation/value", frame, out, implausible_orientation);
  return out;
}

std::vector<std::string> H5mdReader::observable_names() const { return impl_->file.members("/observables"); }

std::vector<double> H5mdReader::observable(const std::string& name) const {
  const std::string dataset = "/observables/" + name + "/value";
  std::vector<double> v = read_rows<double>(impl_->file, dataset, impl_->frames, {});
  const std::string problem = implausible_observable(name, v);
  if (!problem.empty()) impl_->file.fail("dataset " + dataset, problem + " (damaged file?)");
  return v;
}

std::string implausible_observable(const std::string& name, const std::vector<double>& values) {
  const bool energy = name == "translational_kinetic_energy" || name == "rotational_kinetic_energy";
  const bool all_nan = !values.empty() && std::all_of(values.begin(), values.end(), [](double x) { return std::isnan(x); });
  if (energy && all_nan) return {};  // overdamped dynamics: no velocities
  for (std::size_t k = 0; k < values.size(); ++k) {
    const double x = values[k];
    const std::string at = "frame " + std::to_string(k) + ": ";
    if (name == "compressibility_factor" && k == 0 && std::isnan(x)) continue;  // no time span yet
    if (!std::isfinite(x)) return at + "value " + format_real(x) + " is not finite";
    if ((energy || name == "collisions") && x < 0.0) return at + "value " + format_real(x) + " is negative";
  }
  return {};
}

Provenance H5mdReader::provenance() const { return read_provenance(impl_->file, "/provenance"); }

std::size_t h5md_frame_count(const std::filesystem::path& path) { return H5mdReader(path).frames(); }

void copy_h5md_frames(const std::filesystem::path& from, const std::filesystem::path& to, std::size_t frames) {
  const H5mdReader in(from, frames);
  if (in.frames() < frames)
    throw IoError(from.string() + ": has " + std::to_string(in.frames()) + " complete frames, cannot recover " +
                  std::to_string(frames));
  H5mdSetup setup;
  setup.species = in.species();
  setup.radius = in.radius();
  setup.mass = in.mass();
  setup.provenance = in.provenance();
  std::map<std::string, std::vector<double>> series;
  for (const std::string& name : in.observable_names()) {
    series[name] = in.observable(name);
    if (std::find(standard_observables.begin(), standard_observables.end(), name) == standard_observables.end())
      setup.extra_observables.push_back(name);
  }
  H5mdWriter out(to, setup, from.string());
  for (std::size_t k = 0; k < frames; ++k) {
    const auto position = in.positions(k);
    const auto image = in.images(k);
    const auto velocity = in.velocities(k);
    const auto orientation = in.orientations(k);
    H5mdFrame f;
    f.step = in.steps()[k];
    f.time = in.times()[k];
    f.box_edge = in.box_edge(k);
    f.position = position;
    f.image = image;
    f.velocity = velocity;
    f.orientation = orientation;
    f.translational_kinetic_energy = series.at("translational_kinetic_energy")[k];
    f.rotational_kinetic_energy = series.at("rotational_kinetic_energy")[k];
    f.compressibility_factor = series.at("compressibility_factor")[k];
    for (const std::string& name : setup.extra_observables) f.extra_observables[name] = series.at(name)[k];
    out.write_frame(f);
  }
  out.close();
}

}  // namespace edbd::io
