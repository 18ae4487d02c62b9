#pragma once
// Extended XYZ export for OVITO (text; one block per frame):
//   N
//   Lattice="L 0 0 0 L 0 0 0 L" Origin="0 0 0" pbc="T T T" Time=t Properties=species:S:1:pos:R:3:radius:R:1:orientation:R:4
//   T<species> x y z radius qx qy qz qw
// Column order of the orientation: OVITO maps an extended-XYZ "orientation" column of four
// components onto its Orientation.X, .Y, .Z, .W property, i.e. (x, y, z, w) with the scalar part
// LAST, unlike the (w, x, y, z) of the HDF5 files. Numbers are written in the shortest form that
// reads back to the same double.
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>

#include "core/vec.hpp"
#include "io/hdf5.hpp"

namespace edbd::io {

struct ExtxyzFrame {
  double box_edge = 0.0;
  double time = 0.0;
  std::span<const Vec3> position;  // written as given (fold them for OVITO)
  std::span<const double> radius;
  std::span<const Quat> orientation;
  std::span<const int32_t> species;  // written as "T<species>"
};

// Appends frames to a file (truncated first unless append = true). Flushes after every frame.
class ExtxyzWriter {
 public:
  explicit ExtxyzWriter(const std::filesystem::path& path, bool append = false);
  void write_frame(const ExtxyzFrame& frame);
  void close();  // throws IoError if anything failed

 private:
  std::string name_;
  std::ofstream out_;
};

// Writes all frames atomically (temporary + rename).
void write_extxyz(const std::filesystem::path& path, std::span<const ExtxyzFrame> frames);

// Converts frames [first, last) with stride of an H5MD trajectory (H5mdReader) to extended XYZ,
// atomically. last = 0 means all frames. No frame to write is an IoError (an existing output
// keeps its bytes).
void h5md_to_extxyz(const std::filesystem::path& h5md, const std::filesystem::path& xyz, std::size_t first = 0,
                    std::size_t last = 0, std::size_t stride = 1);

}  // namespace edbd::io
