// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The global brightness change and the temporal noise between a frame and
// its reference, from a sample of rows: what the automatic thresholds and
// the brightness compensation are made of.  The noise is measured twice: per
// pixel (the median |difference|, which models independent sensor noise)
// and per 4x4 block (the spread of the blocks' mean |difference|, which
// compressed video makes far wider than independent noise would: JPEG and
// H.264 re-quantise whole 8x8 blocks at a time, in heavy-tailed steps).

#pragma once

#include <cstdint>

#include "frame-pair.hpp"

namespace reldisp {

// Moments of |N(0, s^2)|: mean s * sqrt(2 / pi), deviation s * sqrt(1 - 2 /
// pi).
constexpr double kHalfNormalMean = 0.7978845608;
constexpr double kHalfNormalDeviation = 0.6028102749;

struct NoiseEstimate {
  double gain;       // current / reference brightness
  uint16_t gain_q8;  // the same in 1/256
  double sigma;      // of the compensated difference, grey levels
  double shift;      // its median signed value, grey levels
  double level;      // the frame's mean grey level
  // Of the still 4x4 blocks' mean |compensated difference|, grey levels: a
  // deviation from its median and upper quartile, moving blocks trimmed
  // off.
  double block_deviation;
};

NoiseEstimate estimate_noise(const FramePair &pair);

// Asks for the rows estimate_noise() reads, so that they load while other
// work goes on.
void prefetch_noise_samples(const FramePair &pair);

}  // namespace reldisp
