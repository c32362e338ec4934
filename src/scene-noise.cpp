// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The noise's deviates two ways: gaussian() with the C library, and for a row
// polynomials that the compiler vectorises (built for AVX2 as well, chosen at
// run time), checked against the rounding they feed.

#include "scene-noise.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace reldisp {
namespace scene_noise {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoTo52 = 4503599627370496.0;
constexpr uint64_t kTwoTo52Bits = 0x4330000000000000ULL;
// Box-Muller's two uniforms: the hashes of a key and of the key with these
// bits flipped, the first kept off zero for its logarithm.
constexpr uint64_t kSecondHashBits = 0xa5a5a5a5a5a5a5a5ULL;
constexpr double kLeastFirstUniform = 1e-300;
// Pixels per call of the polynomial pass.
constexpr int kBatch = 64;
// Far above what the polynomials are off by (a few units in the last
// place of the deviate and of the sum): a grey level this close to a
// rounding boundary is worked out again.
constexpr double kDoubt = 1e-9;

// The polynomial pass is cloned for AVX2 (GCC on x86-64), chosen when the
// library is loaded; its helpers are inlined into each clone.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define RELDISP_NOISE_CLONES __attribute__((target_clones("avx2", "default")))
#define RELDISP_NOISE_INLINE __attribute__((always_inline)) inline
#else
#define RELDISP_NOISE_CLONES
#define RELDISP_NOISE_INLINE inline
#endif

RELDISP_NOISE_INLINE double bits_to_double(uint64_t bits) {
  double d;
  std::memcpy(&d, &bits, sizeof(d));
  return d;
}

RELDISP_NOISE_INLINE uint64_t double_to_bits(double d) {
  uint64_t bits;
  std::memcpy(&bits, &d, sizeof(bits));
  return bits;
}

// A whole number below 2^52 as a double, with integer and floating point
// operations only (AVX2 has no conversion of 64-bit integers).
RELDISP_NOISE_INLINE double small_to_double(uint64_t n) {
  return bits_to_double(n | kTwoTo52Bits) - kTwoTo52;
}

// unit() the same way: the 53 bits in two parts, each exact.
RELDISP_NOISE_INLINE double unit_by_parts(uint64_t h) {
  const uint64_t bits = h >> 11;
  const double high = small_to_double(bits >> 21);
  const double low = small_to_double(bits & 0x1fffffULL);
  return (high * 2097152.0 + low) * kUnitScale;
}

// ln(u) for u in (0, 1), u normal: the exponent, and atanh's series for the
// mantissa brought to [sqrt(1/2), sqrt(2)].
RELDISP_NOISE_INLINE double log_unit(double u) {
  const uint64_t bits = double_to_bits(u);
  double exponent = small_to_double(bits >> 52) - 1023.0;
  double m =
      bits_to_double((bits & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);
  const bool high = m > 1.4142135623730951;
  m = high ? m * 0.5 : m;
  exponent = high ? exponent + 1.0 : exponent;
  const double z = (m - 1.0) / (m + 1.0), z2 = z * z;
  // Written out, as in cos_turns().
  double series = 1.0 / 19;
  series = series * z2 + 1.0 / 17;
  series = series * z2 + 1.0 / 15;
  series = series * z2 + 1.0 / 13;
  series = series * z2 + 1.0 / 11;
  series = series * z2 + 1.0 / 9;
  series = series * z2 + 1.0 / 7;
  series = series * z2 + 1.0 / 5;
  series = series * z2 + 1.0 / 3;
  series = series * z2 + 1.0;
  return exponent * 0.69314718055994530942 + 2.0 * z * series;
}

// cos(2 pi u) for u in [0, 1): the nearest quarter turn taken out exactly,
// Taylor series within an eighth of a turn of it.
RELDISP_NOISE_INLINE double cos_turns(double u) {
  // 1/(2k)! and 1/(2k+1)!, k = 8 down to 1.
  static constexpr double kCos[8] = {
      4.779477332387385e-14, 1.1470745597729725e-11,
      2.08767569878681e-09,  2.755731922398589e-07,
      2.48015873015873e-05,  0.001388888888888889,
      0.041666666666666664,  0.5};
  static constexpr double kSin[8] = {
      2.8114572543455206e-15, 7.647163731819816e-13,  1.6059043836821613e-10,
      2.505210838544172e-08,  2.7557319223985893e-06, 0.0001984126984126984,
      0.008333333333333333,   0.16666666666666666};
  const double quarters = std::floor(u * 4.0 + 0.5);
  const double angle = (u * 4.0 - quarters) * (0.5 * kPi);
  const double a2 = angle * angle;
  // Written out: a loop here keeps the caller's loop from being vectorised.
  double c = kCos[1] - kCos[0] * a2, s = kSin[1] - kSin[0] * a2;
  c = kCos[2] - c * a2, s = kSin[2] - s * a2;
  c = kCos[3] - c * a2, s = kSin[3] - s * a2;
  c = kCos[4] - c * a2, s = kSin[4] - s * a2;
  c = kCos[5] - c * a2, s = kSin[5] - s * a2;
  c = kCos[6] - c * a2, s = kSin[6] - s * a2;
  c = kCos[7] - c * a2, s = kSin[7] - s * a2;
  c = 1.0 - c * a2;
  s = (1.0 - s * a2) * angle;
  // Quarter turns 0 to 3: cos, -sin, -cos, sin.
  const int quarter = static_cast<int>(quarters) & 3;
  const double value = (quarter & 1) ? s : c;
  return (quarter == 1 || quarter == 2) ? -value : value;
}

RELDISP_NOISE_CLONES
void approximate_gaussians(uint64_t frame_key, uint64_t first, int count,
                           double *out) {
  for (int i = 0; i < count; i++) {
    const uint64_t key = pixel_key(frame_key, first + i);
    const double u1 =
        std::max(unit_by_parts(splitmix(key)), kLeastFirstUniform);
    const double u2 = unit_by_parts(splitmix(key ^ kSecondHashBits));
    out[i] = std::sqrt(std::max(-2.0 * log_unit(u1), 0.0)) * cos_turns(u2);
  }
}

}  // namespace

uint8_t grey_level(double v) {
  if (!(v > 0.0)) return 0;
  if (v >= 255.0) return 255;
  const long whole = static_cast<long>(v);
  return static_cast<uint8_t>(whole + (v - whole >= 0.5 ? 1 : 0));
}

double gaussian(uint64_t key) {
  const double u1 = std::max(unit(splitmix(key)), kLeastFirstUniform);
  const double u2 = unit(splitmix(key ^ kSecondHashBits));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * kPi * u2);
}

uint8_t noisy_grey(double clean, double sigma, uint64_t key) {
  return grey_level(clean + sigma * gaussian(key));
}

void noisy_row(const float *clean, double gain, double sigma,
               uint64_t frame_key, uint64_t first, int count, uint8_t *out) {
  double deviates[kBatch];
  for (int start = 0; start < count; start += kBatch) {
    const int n = std::min(kBatch, count - start);
    approximate_gaussians(frame_key, first + start, n, deviates);
    for (int i = 0; i < n; i++) {
      const double v = clean[start + i] * gain;
      const double noisy = v + sigma * deviates[i];
      const double doubt = kDoubt * (1.0 + std::fabs(v) +
                                     sigma * (1.0 + std::fabs(deviates[i])));
      const double from_half = std::fabs(noisy - std::floor(noisy) - 0.5);
      out[start + i] =
          from_half > doubt
              ? grey_level(noisy)
              : noisy_grey(v, sigma, pixel_key(frame_key, first + start + i));
    }
  }
}

}  // namespace scene_noise
}  // namespace reldisp
