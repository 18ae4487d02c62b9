#include "io/extxyz.hpp"
#include "pipeline/stages.hpp"

namespace edbd::pipeline {

int export_xyz(const cli::Invocation& invocation) {
  const io::OutputLock lock = claim_outputs(invocation, {{"--output", invocation.output}}, {{"--input", invocation.input}});
  io::h5md_to_extxyz(invocation.input, invocation.output);
  invocation.log() << invocation.program << ": wrote " << invocation.output << "\n";
  return 0;
}

}  // namespace edbd::pipeline
