// SPDX-License-Identifier: LGPL-2.1-or-later
//
// A camera's frame and the reference it is differenced against, and
// where the frame's motion is a band's.

#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace reldisp {

// A camera's band blocks (ThinBands) as bit rows, words 64-bit words a
// row of blocks, block_size px square; bits null when it found none.
struct BandBlocks {
  const uint64_t *bits = nullptr;
  int words = 0;
  int blocks_x = 0, blocks_y = 0;
  int block_size = 1;
  // Whether a band block lies on pixel row y within pixel columns
  // [x0, x1).
  bool on_row(int y, int x0, int x1) const {
    if (!bits) return false;
    const int by = y / block_size;
    if (by < 0 || by >= blocks_y) return false;
    const uint64_t *row = bits + static_cast<size_t>(by) * words;
    const int b0 = std::max(0, x0 / block_size);
    const int b1 = std::min(blocks_x, (x1 + block_size - 1) / block_size);
    for (int b = b0; b < b1; b++)
      if ((row[b / 64] >> (b % 64)) & 1) return true;
    return false;
  }
};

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
