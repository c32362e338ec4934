// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Hand-placed fills, drawn on a flat frame and analysed frame by frame:
// the core tests' way to put a mover exactly where a case needs it.

#pragma once

#include <glib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "reldisp-core.h"
#include "synthetic-stereo.hpp"

namespace filled {

// Each fill of left and right, drawn on a flat frame, analysed after that
// frame: what appeared is what moved.
struct Fill {
  int x0, x1, y0, y1;
  uint8_t level;
  // Not 0: a fixed pseudo-random texture around level instead of a flat
  // fill, drawn from the fill's left edge, so that the same texture
  // appears in the other view where the fill is shifted.
  uint32_t texture = 0;
  // Where the texture is drawn from instead, when not -1: a fill over part
  // of another one, with the same texture, shows it brighter or darker.
  int texture_origin = -1;
  // Not null: these smooth waves instead (drawn from the same origin),
  // whose pictures fit best nearest their place and less and less away
  // from it, as a real surface's do; pixel noise fits at its place alone.
  const synthetic::Texture *waves = nullptr;
};

// One frame's fills per view.
struct FilledFrame {
  std::vector<Fill> left, right;
};

inline ReldispParams default_params() {
  ReldispParams p;
  reldisp_params_init_defaults(&p);
  return p;
}

inline uint8_t textured(const Fill &f, int x, int y) {
  const int origin = f.texture_origin >= 0 ? f.texture_origin : f.x0;
  if (f.waves)
    return static_cast<uint8_t>(
        std::clamp(std::lround(f.waves->at(x - origin, y)), 0L, 255L));
  uint32_t h = static_cast<uint32_t>(x - origin) * 73856093u ^
               static_cast<uint32_t>(y) * 19349663u ^ f.texture * 83492791u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return static_cast<uint8_t>(
      std::clamp(f.level - 50 + static_cast<int>(h % 100), 0, 255));
}

// Each frame drawn on a flat picture and analysed in turn, 30 a second,
// after a first frame with nothing on it; the results of all but that one.
inline std::vector<ReldispResult> analyse_frames(
    const std::vector<FilledFrame> &frames,
    const ReldispParams &p = default_params()) {
  const int w = 320, h = 200;
  synthetic::Image flat(w, h);
  synthetic::render(flat, nullptr, 60, {0, 0, 0, 0}, nullptr, 0);
  auto paint = [&flat](const std::vector<Fill> &fills) {
    synthetic::Image im = flat;
    for (const Fill &f : fills)
      for (int y = f.y0; y < f.y1; y++)
        for (int x = f.x0; x < f.x1; x++)
          im.row(y)[x] = f.texture || f.waves ? textured(f, x, y) : f.level;
    return im;
  };
  ReldispAnalyzer *a = reldisp_analyzer_new(&p, nullptr);
  g_assert_nonnull(a);
  ReldispResult r;
  const ReldispPlane b{flat.pixels.data(), w, h, flat.stride};
  g_assert_cmpint(reldisp_analyzer_process(a, &b, &b, 0, &r), ==, RELDISP_OK);
  std::vector<ReldispResult> results;
  for (size_t i = 0; i < frames.size(); i++) {
    const synthetic::Image left = paint(frames[i].left);
    const synthetic::Image right = paint(frames[i].right);
    const ReldispPlane pl{left.pixels.data(), w, h, left.stride};
    const ReldispPlane pr{right.pixels.data(), w, h, right.stride};
    const int64_t t = static_cast<int64_t>((i + 1) * 1e9 / 30.0 + 0.5);
    g_assert_cmpint(reldisp_analyzer_process(a, &pl, &pr, t, &r), ==,
                    RELDISP_OK);
    results.push_back(r);
  }
  reldisp_analyzer_free(a);
  return results;
}

// The fills drawn on a flat frame, analysed after that frame: what
// appeared is what moved.
inline ReldispResult analyse_fills(const std::vector<Fill> &left_fills,
                                   const std::vector<Fill> &right_fills) {
  return analyse_frames({{left_fills, right_fills}}).back();
}

}  // namespace filled
