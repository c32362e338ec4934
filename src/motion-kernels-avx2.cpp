// SPDX-License-Identifier: LGPL-2.1-or-later
// The motion kernels compiled for AVX2 (this file is built with -mavx2 and
// only called where the processor has it).

#define RELDISP_KERNELS_VARIANT avx2
#include "motion-kernels-impl.hpp"
