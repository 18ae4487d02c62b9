#include "io/extxyz.hpp"

#include <cmath>

#include "base/number_text.hpp"
#include "io/atomic_file.hpp"
#include "io/h5md.hpp"

namespace edbd::io {

ExtxyzWriter::ExtxyzWriter(const std::filesystem::path& path, bool append)
    : name_(path.string()), out_(path, append ? std::ios::app : std::ios::trunc) {
  if (!out_) throw IoError(name_ + ": cannot open for writing");
}

void ExtxyzWriter::write_frame(const ExtxyzFrame& f) {
  const std::size_t n = f.position.size();
  if (f.radius.size() != n || f.orientation.size() != n || f.species.size() != n)
    throw IoError(name_ + ": position, radius, orientation and species need the same number of entries");
  if (!(f.box_edge > 0.0) || !std::isfinite(f.box_edge)) throw IoError(name_ + ": box edge must be positive and finite");
  std::string s;
  s.reserve(64 * n + 256);
  s += std::to_string(n);
  s += "\nLattice=\"";
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      if (r || c) s += ' ';
      append_real(s, r == c ? f.box_edge : 0.0, RealStyle::plain);
    }
  s += "\" Origin=\"0 0 0\" pbc=\"T T T\" Time=";
  append_real(s, f.time, RealStyle::plain);
  s += " Properties=species:S:1:pos:R:3:radius:R:1:orientation:R:4\n";
  for (std::size_t i = 0; i < n; ++i) {
    s += 'T';
    s += std::to_string(f.species[i]);
    for (int k = 0; k < 3; ++k) {
      s += ' ';
      append_real(s, f.position[i][k], RealStyle::plain);
    }
    s += ' ';
    append_real(s, f.radius[i], RealStyle::plain);
    const Quat& q = f.orientation[i];
    for (double c : {q.x(), q.y(), q.z(), q.w()}) {
      s += ' ';
      append_real(s, c, RealStyle::plain);
    }
    s += '\n';
  }
  out_ << s;
  out_.flush();
  if (!out_) throw IoError(name_ + ": write failed (disk full?)");
}

void ExtxyzWriter::close() {
  out_.close();
  if (!out_) throw IoError(name_ + ": write failed (disk full?)");
}

void write_extxyz(const std::filesystem::path& path, std::span<const ExtxyzFrame> frames) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    ExtxyzWriter w(tmp);
    for (const ExtxyzFrame& f : frames) w.write_frame(f);
    w.close();
  });
}

void h5md_to_extxyz(const std::filesystem::path& h5md, const std::filesystem::path& xyz, std::size_t first,
                    std::size_t last, std::size_t stride) {
  const H5mdReader in(h5md);
  if (in.frames() == 0) throw IoError(h5md.string() + ": no complete frame: nothing to export");
  if (last == 0 || last > in.frames()) last = in.frames();
  if (stride == 0) stride = 1;
  if (first >= last)
    throw IoError(h5md.string() + ": no frame in [" + std::to_string(first) + ", " + std::to_string(last) +
                  "): nothing to export");
  write_atomically(xyz, [&](const std::filesystem::path& tmp) {
    ExtxyzWriter w(tmp);
    for (std::size_t k = first; k < last; k += stride) {
      const std::vector<Vec3> r = in.positions(k);
      const std::vector<Quat> q = in.orientations(k);
      w.write_frame({in.box_edge(k), in.times()[k], r, in.radius(), q, in.species()});
    }
    w.close();
  });
}

}  // namespace edbd::io
