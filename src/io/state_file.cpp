#include "io/state_file.hpp"

#include <cmath>

#include "io/atomic_file.hpp"
#include "io/value_checks.hpp"

namespace edbd::io {

namespace {

using Dims = std::vector<hsize_t>;

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) out[3 * i + k] = v[i][k];
  return out;
}

std::vector<Vec3> unflatten(const std::vector<double>& f) {
  std::vector<Vec3> out(f.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Vec3(f[3 * i], f[3 * i + 1], f[3 * i + 2]);
  return out;
}

// A problem found in a particle state: which array, and what.
struct Problem {
  std::string field, what;
  explicit operator bool() const { return !field.empty(); }
};

bool finite(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }
bool finite(const Quat& q) {
  return std::isfinite(q.w()) && std::isfinite(q.x()) && std::isfinite(q.y()) && std::isfinite(q.z());
}

Problem check_particles(const ParticleState& s) {
  const std::size_t n = s.size();
  if (n == 0) return {"position", "no particles"};
  auto length = [&](const char* name, std::size_t m) -> Problem {
    if (m != n) return {name, "length " + std::to_string(m) + ", expected " + std::to_string(n)};
    return {};
  };
  for (Problem p : {length("velocity", s.velocity.size()), length("local_time", s.local_time.size()),
                    length("image", s.image.size()), length("radius", s.radius.size()),
                    length("mass", s.mass.size()), length("inertia", s.inertia.size()),
                    length("spin", s.spin.size()), length("orientation", s.orientation.size())})
    if (p) return p;
  auto at = [](std::size_t i) { return "particle " + std::to_string(i) + ": "; };
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(s.position[i])) return {"position", at(i) + "not finite"};
    if (!finite(s.velocity[i])) return {"velocity", at(i) + "not finite"};
    if (!std::isfinite(s.local_time[i])) return {"local_time", at(i) + "not finite"};
    if (!finite(s.spin[i])) return {"spin", at(i) + "not finite"};
    if (!finite(s.orientation[i])) return {"orientation", at(i) + "not finite"};
    if (!(s.radius[i] > 0.0) || !std::isfinite(s.radius[i])) return {"radius", at(i) + "must be positive and finite"};
    if (!(s.mass[i] > 0.0) || !std::isfinite(s.mass[i])) return {"mass", at(i) + "must be positive and finite"};
    if (!(s.inertia[i] > 0.0) || !std::isfinite(s.inertia[i]))
      return {"inertia", at(i) + "must be positive and finite"};
  }
  return {};
}

Problem check_engine(const EngineState& e) {
  if (Problem p = check_particles(e.particles)) return {"particles/" + p.field, p.what};
  const std::size_t n = e.particles.size();
  auto length = [&](const char* name, std::size_t m, bool may_be_empty = false) -> Problem {
    if (m != n && !(may_be_empty && m == 0))
      return {name, "length " + std::to_string(m) + ", expected " + std::to_string(n) +
                        (may_be_empty ? " or 0" : "")};
    return {};
  };
  for (Problem p : {length("list_centre", e.list_centre.size()), length("neighbour_count", e.neighbour_count.size()),
                    length("event_time", e.event_time.size()), length("event_partner", e.event_partner.size()),
                    length("partner_count", e.partner_count.size()),
                    length("collision_count", e.collision_count.size()),
                    length("last_collision", e.last_collision.size(), true),
                    length("spin_epoch", e.spin_epoch.size(), true)})
    if (p) return p;
  uint64_t total = 0;
  for (uint32_t c : e.neighbour_count) total += c;
  if (total != e.neighbour_ids.size())
    return {"neighbour_ids", "length " + std::to_string(e.neighbour_ids.size()) + ", expected " +
                                 std::to_string(total) + " (sum of neighbour_count)"};
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(e.list_centre[i])) return {"list_centre", "particle " + std::to_string(i) + ": not finite"};
    if (std::isnan(e.event_time[i])) return {"event_time", "particle " + std::to_string(i) + ": NaN"};
  }
  for (std::size_t i = 0; i < e.last_collision.size(); ++i)
    if (std::isnan(e.last_collision[i])) return {"last_collision", "particle " + std::to_string(i) + ": NaN"};
  if (!(e.box_edge > 0.0) || !std::isfinite(e.box_edge)) return {"box_edge", "must be positive and finite"};
  if (!std::isfinite(e.time)) return {"time", "not finite"};
  if (std::isnan(e.horizon)) return {"horizon", "NaN"};
  if (!std::isfinite(e.skin)) return {"skin", "not finite"};
  if (std::isnan(e.orientation_reference)) return {"orientation_reference", "NaN"};
  return {};
}

template <class T>
void write_vector(const H5File& f, const std::string& path, const std::vector<T>& v) {
  f.write_dataset<T>(path, v.data(), {v.size()});
}

void write_vec3s(const H5File& f, const std::string& path, const std::vector<Vec3>& v) {
  const std::vector<double> flat = flatten(v);
  f.write_dataset<double>(path, flat.data(), {v.size(), 3});
}

std::vector<Vec3> read_vec3s(const H5File& f, const std::string& path, std::size_t n) {
  return unflatten(f.read_dataset<double>(path, {n, 3}));
}

// Number of particles from the shape of <group>/position, which must be [N][3].
std::size_t particle_count(const H5File& f, const std::string& group) {
  const std::string path = group + "/position";
  const Dims dims = f.shape(path);
  if (dims.size() != 2 || dims[1] != 3) f.fail("dataset " + path, "shape " + shape_string(dims) + ", expected [N][3]");
  if (dims[0] == 0) f.fail("dataset " + path, "no particles");
  return static_cast<std::size_t>(dims[0]);
}

// Reads a per-particle array of length n, or optionally of length 0.
template <class T>
std::vector<T> read_optional_length(const H5File& f, const std::string& path, std::size_t n) {
  const Dims dims = f.shape(path);
  if (dims.size() == 1 && dims[0] == 0) return {};
  return f.read_dataset<T>(path, {n});
}

void fail_problem(const H5File& f, const std::string& group, const Problem& p) {
  f.fail("dataset " + group + "/" + p.field, p.what);
}

// Values no run writes (io/value_checks.hpp): positions far outside the box, orientations that
// are not rotations.
void check_plausible(const H5File& f, const std::string& group, const ParticleState& s, double box_edge) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::string at = "particle " + std::to_string(i) + ": ";
    if (std::string p = implausible_position(s.position[i], box_edge); !p.empty())
      f.fail("dataset " + group + "/position", at + p + " (damaged file?)");
    if (std::string p = implausible_orientation(s.orientation[i]); !p.empty())
      f.fail("dataset " + group + "/orientation", at + p + " (damaged file?)");
  }
}

}  // namespace

void write_particles(const H5File& f, const std::string& g, const ParticleState& s) {
  if (Problem p = check_particles(s)) f.fail("cannot write " + g + "/" + p.field + ": " + p.what);
  const std::size_t n = s.size();
  f.create_group(g);
  write_vec3s(f, g + "/position", s.position);
  write_vec3s(f, g + "/velocity", s.velocity);
  write_vector(f, g + "/local_time", s.local_time);
  std::vector<int32_t> image(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) image[3 * i + k] = s.image[i][k];
  f.write_dataset<int32_t>(g + "/image", image.data(), {n, 3});
  write_vector(f, g + "/radius", s.radius);
  write_vector(f, g + "/mass", s.mass);
  write_vector(f, g + "/inertia", s.inertia);
  write_vec3s(f, g + "/spin", s.spin);
  std::vector<double> q(4 * n);
  for (std::size_t i = 0; i < n; ++i) {
    q[4 * i] = s.orientation[i].w();
    q[4 * i + 1] = s.orientation[i].x();
    q[4 * i + 2] = s.orientation[i].y();
    q[4 * i + 3] = s.orientation[i].z();
  }
  f.write_dataset<double>(g + "/orientation", q.data(), {n, 4});
  f.write_string_attribute(g + "/orientation", "components", "w x y z");
}

ParticleState read_particles(const H5File& f, const std::string& g) {
  f.open_group(g);
  const std::size_t n = particle_count(f, g);
  ParticleState s;
  s.position = read_vec3s(f, g + "/position", n);
  s.velocity = read_vec3s(f, g + "/velocity", n);
  s.local_time = f.read_dataset<double>(g + "/local_time", {n});
  const std::vector<int32_t> image = f.read_dataset<int32_t>(g + "/image", {n, 3});
  s.image.resize(n);
  for (std::size_t i = 0; i < n; ++i) s.image[i] = {image[3 * i], image[3 * i + 1], image[3 * i + 2]};
  s.radius = f.read_dataset<double>(g + "/radius", {n});
  s.mass = f.read_dataset<double>(g + "/mass", {n});
  s.inertia = f.read_dataset<double>(g + "/inertia", {n});
  s.spin = read_vec3s(f, g + "/spin", n);
  const std::vector<double> q = f.read_dataset<double>(g + "/orientation", {n, 4});
  s.orientation.resize(n);
  for (std::size_t i = 0; i < n; ++i) s.orientation[i] = Quat(q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]);
  if (Problem p = check_particles(s)) fail_problem(f, g, p);
  return s;
}

void write_engine_state(const H5File& f, const std::string& g, const EngineState& e) {
  if (Problem p = check_engine(e)) f.fail("cannot write " + g + "/" + p.field + ": " + p.what);
  f.create_group(g);
  f.write_attribute<double>(g, "box_edge", e.box_edge);
  f.write_attribute<double>(g, "time", e.time);
  f.write_attribute<double>(g, "horizon", e.horizon);
  f.write_attribute<uint64_t>(g, "next_redraw_index", e.next_redraw_index);
  f.write_attribute<double>(g, "orientation_reference", e.orientation_reference);
  f.write_attribute<double>(g, "skin", e.skin);
  write_particles(f, g + "/particles", e.particles);
  write_vec3s(f, g + "/list_centre", e.list_centre);
  write_vector(f, g + "/neighbour_count", e.neighbour_count);
  write_vector(f, g + "/neighbour_ids", e.neighbour_ids);
  write_vector(f, g + "/event_time", e.event_time);
  write_vector(f, g + "/event_partner", e.event_partner);
  write_vector(f, g + "/partner_count", e.partner_count);
  write_vector(f, g + "/collision_count", e.collision_count);
  write_vector(f, g + "/last_collision", e.last_collision);
  write_vector(f, g + "/spin_epoch", e.spin_epoch);
  const std::string c = g + "/counters";
  f.create_group(c);
  const SimulationCounters& k = e.counters;
  f.write_attribute<uint64_t>(c, "collisions", k.collisions);
  f.write_attribute<uint64_t>(c, "list_rebuilds", k.list_rebuilds);
  f.write_attribute<uint64_t>(c, "stale_events", k.stale_events);
  f.write_attribute<uint64_t>(c, "elastic_tc_collisions", k.elastic_tc_collisions);
  f.write_attribute<uint64_t>(c, "translational_redraws", k.translational_redraws);
  f.write_attribute<uint64_t>(c, "predictions", k.predictions);
  f.write_attribute<uint64_t>(c, "pair_checks", k.pair_checks);
  f.write_attribute<double>(c, "virial", k.virial);
  f.write_attribute<double>(c, "energy_change", k.energy_change);
}

EngineState read_engine_state(const H5File& f, const std::string& g) {
  f.open_group(g);
  EngineState e;
  e.box_edge = f.read_attribute<double>(g, "box_edge");
  e.time = f.read_attribute<double>(g, "time");
  e.horizon = f.read_attribute<double>(g, "horizon");
  e.next_redraw_index = f.read_attribute<uint64_t>(g, "next_redraw_index");
  e.orientation_reference = f.read_attribute<double>(g, "orientation_reference");
  e.skin = f.read_attribute<double>(g, "skin");
  e.particles = read_particles(f, g + "/particles");
  const std::size_t n = e.particles.size();
  e.list_centre = read_vec3s(f, g + "/list_centre", n);
  e.neighbour_count = f.read_dataset<uint32_t>(g + "/neighbour_count", {n});
  uint64_t total = 0;
  for (uint32_t c : e.neighbour_count) total += c;
  e.neighbour_ids = f.read_dataset<uint32_t>(g + "/neighbour_ids", {total});
  e.event_time = f.read_dataset<double>(g + "/event_time", {n});
  e.event_partner = f.read_dataset<uint32_t>(g + "/event_partner", {n});
  e.partner_count = f.read_dataset<uint32_t>(g + "/partner_count", {n});
  e.collision_count = f.read_dataset<uint32_t>(g + "/collision_count", {n});
  e.last_collision = read_optional_length<double>(f, g + "/last_collision", n);
  e.spin_epoch = read_optional_length<uint64_t>(f, g + "/spin_epoch", n);
  const std::string c = g + "/counters";
  SimulationCounters& k = e.counters;
  k.collisions = f.read_attribute<uint64_t>(c, "collisions");
  k.list_rebuilds = f.read_attribute<uint64_t>(c, "list_rebuilds");
  k.stale_events = f.read_attribute<uint64_t>(c, "stale_events");
  k.elastic_tc_collisions = f.read_attribute<uint64_t>(c, "elastic_tc_collisions");
  k.translational_redraws = f.read_attribute<uint64_t>(c, "translational_redraws");
  k.predictions = f.read_attribute<uint64_t>(c, "predictions");
  k.pair_checks = f.read_attribute<uint64_t>(c, "pair_checks");
  k.virial = f.read_attribute<double>(c, "virial");
  k.energy_change = f.read_attribute<double>(c, "energy_change");
  if (Problem p = check_engine(e)) {
    if (p.field == "box_edge" || p.field == "time" || p.field == "horizon" || p.field == "skin" ||
        p.field == "orientation_reference")
      f.fail("group " + g, "attribute " + p.field + ": " + p.what);
    fail_problem(f, g, p);
  }
  return e;
}

void write_state_file(const std::filesystem::path& path, const ParticleState& particles, double box_edge,
                      double time, const Provenance& provenance, const EngineState* engine,
                      const std::map<std::string, double>& observables,
                      const std::map<std::string, std::vector<double>>& observable_arrays) {
  const std::string name = path.string();
  // Validate before touching the disk.
  if (Problem p = check_particles(particles)) throw IoError(name + ": cannot write particles/" + p.field + ": " + p.what);
  if (!(box_edge > 0.0) || !std::isfinite(box_edge)) throw IoError(name + ": cannot write: box edge must be positive and finite");
  if (!std::isfinite(time)) throw IoError(name + ": cannot write: time must be finite");
  if (engine)
    if (Problem p = check_engine(*engine)) throw IoError(name + ": cannot write engine/" + p.field + ": " + p.what);

  AtomicOutputFile out(path);
  {
    H5File f = H5File::create(out.temporary(), name);
    f.write_string_attribute("/", "format", state_format);
    f.write_attribute<int32_t>("/", "schema_version", state_schema_version);
    f.write_attribute<double>("/", "box_edge", box_edge);
    f.write_attribute<double>("/", "time", time);
    f.write_attribute<uint64_t>("/", "n_particles", particles.size());
    write_particles(f, "/particles", particles);
    write_provenance(f, "/provenance", provenance);
    f.create_group("/observables");
    for (const auto& [key, value] : observables) write_scalar(f, "/observables/" + key, value);
    for (const auto& [key, values] : observable_arrays) write_array(f, "/observables/" + key, values);
    if (engine) write_engine_state(f, "/engine", *engine);
    f.close();
  }
  out.commit();
}

void write_state_file(const std::filesystem::path& path, const StateFile& s) {
  write_state_file(path, s.particles, s.box_edge, s.time, s.provenance, s.engine ? &*s.engine : nullptr,
                   s.observables, s.observable_arrays);
}

StateFile read_state_file(const std::filesystem::path& path) {
  H5File f = H5File::open(path, H5File::Mode::read_only);
  if (!f.has_attribute("/", "format"))
    f.fail("not an edbd state file (no 'format' attribute at the root)");
  const std::string format = f.read_string_attribute("/", "format");
  if (format != state_format) f.fail("format '" + format + "', expected '" + state_format + "'");
  if (!f.has_attribute("/", "schema_version")) f.fail("no 'schema_version' attribute at the root");
  const int64_t version = f.read_attribute<int64_t>("/", "schema_version");
  if (version != state_schema_version)
    f.fail("schema version " + std::to_string(version) + ", this program reads " +
           std::to_string(state_schema_version));
  StateFile s;
  s.box_edge = f.read_attribute<double>("/", "box_edge");
  s.time = f.read_attribute<double>("/", "time");
  if (!(s.box_edge > 0.0) || !std::isfinite(s.box_edge)) f.fail("attribute box_edge: must be positive and finite");
  if (!std::isfinite(s.time)) f.fail("attribute time: not finite");
  s.particles = read_particles(f, "/particles");
  check_plausible(f, "/particles", s.particles, s.box_edge);
  s.provenance = read_provenance(f, "/provenance");
  if (f.exists("/observables")) {
    for (const std::string& key : f.members("/observables")) {
      const std::string p = "/observables/" + key;
      const Dims dims = f.shape(p);
      if (dims.empty())
        s.observables[key] = read_scalar(f, p);
      else
        s.observable_arrays[key] = read_array(f, p);
    }
  }
  if (f.exists("/engine")) {
    s.engine = read_engine_state(f, "/engine");
    check_plausible(f, "/engine/particles", s.engine->particles, s.engine->box_edge);
  }
  return s;
}

}  // namespace edbd::io
