// SPDX-License-Identifier: LGPL-2.1-or-later
//
// A camera's frame and the reference it is differenced against.

#pragma once

#include <cstddef>
#include <cstdint>

namespace reldisp {

// Both width x height, each with its own stride in bytes.
struct FramePair {
  const uint8_t *cur;
  ptrdiff_t cur_stride;
  const uint8_t *ref;
  ptrdiff_t ref_stride;
  int width;
  int height;

  const uint8_t *cur_row(int y) const {
    return cur + static_cast<ptrdiff_t>(y) * cur_stride;
  }
  const uint8_t *ref_row(int y) const {
    return ref + static_cast<ptrdiff_t>(y) * ref_stride;
  }
};

}  // namespace reldisp
