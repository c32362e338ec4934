// SPDX-License-Identifier: LGPL-2.1-or-later
// The motion kernels for the baseline instruction set.

#define RELDISP_KERNELS_VARIANT baseline
#include "motion-kernels-impl.hpp"
