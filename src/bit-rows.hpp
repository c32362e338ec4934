// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Rows of blocks as bits, 64 to a word (bit x of a row in word x / 64):
// the masks and counts the block grid, the bands and the division share.

#pragma once

#include <algorithm>
#include <cstdint>

namespace reldisp {

// The bits of word i of a row that lie in columns [x0, x1).
inline uint64_t columns_in_word(int i, int x0, int x1) {
  const int lo = std::max(0, x0 - 64 * i), hi = std::min(64, x1 - 64 * i);
  if (hi <= lo) return 0;
  const uint64_t below_hi = hi == 64 ? ~uint64_t{0} : (uint64_t{1} << hi) - 1;
  return below_hi & (~uint64_t{0} << lo);
}

// Inline: without a popcnt instruction in the baseline build GCC calls a
// library function.
inline int popcount(uint64_t w) {
  w -= (w >> 1) & 0x5555555555555555u;
  w = (w & 0x3333333333333333u) + ((w >> 2) & 0x3333333333333333u);
  w = (w + (w >> 4)) & 0x0f0f0f0f0f0f0f0fu;
  return static_cast<int>((w * 0x0101010101010101u) >> 56);
}

}  // namespace reldisp
