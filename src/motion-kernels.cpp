// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Chooses the kernels for the processor: AVX2 where it has it (x86-64 builds),
// the baseline otherwise.

#include "motion-kernels.hpp"

namespace reldisp {
namespace kernels {

namespace baseline {
const Table &table();
}
#ifdef RELDISP_HAVE_AVX2_KERNELS
namespace avx2 {
const Table &table();
}
#endif

const Table &baseline_kernels() { return baseline::table(); }

const Table &best_kernels() {
#ifdef RELDISP_HAVE_AVX2_KERNELS
  static const Table &chosen =
      __builtin_cpu_supports("avx2") ? avx2::table() : baseline::table();
  return chosen;
#else
  return baseline::table();
#endif
}

}  // namespace kernels
}  // namespace reldisp
