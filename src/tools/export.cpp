// edbd-export: an H5MD trajectory as extended XYZ with orientation columns (for OVITO).
#include "pipeline/stages.hpp"

int main(int argc, char** argv) {
  const edbd::cli::ProgramSpec spec{
      .name = "export",
      .summary = "Converts an H5MD trajectory to extended XYZ (species, position, radius, "
                 "orientation x y z w) that OVITO reads with orientations.",
      .input = "H5MD trajectory",
      .output = "extended XYZ file to write",
      .resume = false,
      .extra_options = {}};
  return edbd::cli::run_program(argc, argv, spec, edbd::pipeline::export_xyz);
}
