// The kernel variants the engine must offer on this CPU (contact kernels, normal triples): the
// baseline, then AVX2 and AVX-512 where the CPU has them, widest last. Header-only.
#pragma once

#include <string>
#include <vector>

namespace edbd::test_support {

inline std::vector<std::string> expected_variant_names(const std::string& baseline) {
  std::vector<std::string> names{baseline};
#if defined(__x86_64__) && defined(__GNUC__)
  if (__builtin_cpu_supports("avx2")) names.emplace_back("avx2");
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("avx512f")) names.emplace_back("avx512");
#endif
  return names;
}

}  // namespace edbd::test_support
