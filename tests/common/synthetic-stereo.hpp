// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Synthetic stereo footage with known geometry, for the core's tests and the
// core demo: a static textured background and a textured rectangle whose
// edges sit at exact sub-pixel positions (area-weighted edge pixels).

#pragma once

#include <cstdint>
#include <random>
#include <vector>

namespace synthetic {

struct Image {
  int width = 0;
  int height = 0;
  int stride = 0;
  std::vector<uint8_t> pixels;

  Image() = default;
  Image(int w, int h, int padding = 0)
      : width(w),
        height(h),
        stride(w + padding),
        pixels(static_cast<size_t>(w + padding) * h, 0) {}
  uint8_t *row(int y) {
    return pixels.data() + static_cast<size_t>(y) * stride;
  }
  const uint8_t *row(int y) const {
    return pixels.data() + static_cast<size_t>(y) * stride;
  }
};

// A band-limited texture defined on continuous coordinates, so shifting it
// by a fraction of a pixel is exact.
class Texture {
 public:
  Texture(uint32_t seed, double mean, double amplitude, double min_period);
  double at(double u, double v) const;

 private:
  struct Wave {
    double ku, kv, phase, gain;
  };
  std::vector<Wave> waves_;
  double mean_;
};

struct Rect {
  double x0, y0, x1, y1;  // edges, pixel i spans [i, i + 1)
};

// Fills every pixel with the background texture (or a flat level when
// background is null), then paints the rectangle with its texture, which is
// attached to the rectangle (moves with it).  Edge pixels blend by area.
void render(Image &image, const Texture *background, double flat_level,
            const Rect &rect, const Texture *object, double object_level);

// Adds N(0, sigma^2) noise, rounding and clamping to 0..255.
void add_noise(Image &image, double sigma, std::mt19937 &rng);

}  // namespace synthetic
