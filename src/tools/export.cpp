// edbd-export: an H5MD trajectory as extended XYZ with orientation columns (for OVITO).
#include "io/extxyz.hpp"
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
  return edbd::cli::run_program(argc, argv, spec, [](const edbd::cli::Invocation& inv) {
    edbd::io::h5md_to_extxyz(inv.input, inv.output);
    inv.log() << inv.program << ": wrote " << inv.output << "\n";
    return 0;
  });
}
