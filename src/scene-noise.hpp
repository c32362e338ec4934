// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The synthetic scene's randomness: a hash of a key for each texture lattice
// point and each pixel's sensor noise, and the noise's normal deviates, worked
// out for a whole row at once where the processor allows it.

#pragma once

#include <cstddef>
#include <cstdint>

namespace reldisp {
namespace scene_noise {

inline uint64_t splitmix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The top 53 bits of a hash as a number in [0, 1): their value times this.
constexpr double kUnitScale = 1.0 / 9007199254740992.0;  // 2^-53
inline double unit(uint64_t h) { return (h >> 11) * kUnitScale; }

// The noise key of pixel index (y * width + x) in the frame of frame_key.
inline uint64_t pixel_key(uint64_t frame_key, uint64_t index) {
  return frame_key ^ (index << 1);
}

// The standard normal deviate of key: Box-Muller on two hashes of it, with
// the C library's logarithm and cosine.
double gaussian(uint64_t key);

// A brightness as a grey level: rounded half away from zero, clamped to
// 0..255 (NaN to 0).
uint8_t grey_level(double v);

// grey_level() of clean with sigma times the deviate of key added.
uint8_t noisy_grey(double clean, double sigma, uint64_t key);

// noisy_grey() of each of count pixels of clean brightness clean[i] * gain,
// the key of pixel i being pixel_key(frame_key, first + i).  The deviates are
// first taken from polynomials, a few at a time; a pixel whose grey level they
// leave in doubt is worked out again with gaussian(), so that the result is
// noisy_grey()'s exactly.
void noisy_row(const float *clean, double gain, double sigma,
               uint64_t frame_key, uint64_t first, int count, uint8_t *out);

}  // namespace scene_noise
}  // namespace reldisp
