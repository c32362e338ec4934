// SPDX-License-Identifier: LGPL-2.1-or-later

#include "synthetic-stereo.hpp"

#include <algorithm>
#include <cmath>

namespace synthetic {

namespace {
constexpr double kTwoPi = 6.283185307179586;

double overlap(double a0, double a1, double b0, double b1) {
  return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

uint8_t to_grey(double v) {
  return static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}
}  // namespace

Texture::Texture(uint32_t seed, double mean, double amplitude,
                 double min_period)
    : mean_(mean) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int count = 12;
  for (int i = 0; i < count; i++) {
    const double period = min_period * (1.0 + 6.0 * unit(rng));
    const double angle = kTwoPi * unit(rng);
    const double k = kTwoPi / period;
    waves_.push_back({k * std::cos(angle), k * std::sin(angle),
                      kTwoPi * unit(rng), amplitude / count * 2.0});
  }
}

double Texture::at(double u, double v) const {
  double sum = mean_;
  for (const Wave &w : waves_)
    sum += w.gain * std::sin(w.ku * u + w.kv * v + w.phase);
  return sum;
}

void render(Image &image, const Texture *background, double flat_level,
            const Rect &rect, const Texture *object, double object_level) {
  for (int y = 0; y < image.height; y++) {
    uint8_t *row = image.row(y);
    const double cy = overlap(y, y + 1, rect.y0, rect.y1);
    for (int x = 0; x < image.width; x++) {
      const double bg =
          background ? background->at(x + 0.5, y + 0.5) : flat_level;
      const double c = cy * overlap(x, x + 1, rect.x0, rect.x1);
      double v = bg;
      if (c > 0.0) {
        const double fg = object
                              ? object->at(x + 0.5 - rect.x0, y + 0.5 - rect.y0)
                              : object_level;
        v = c * fg + (1.0 - c) * bg;
      }
      row[x] = to_grey(v);
    }
  }
}

void add_noise(Image &image, double sigma, std::mt19937 &rng) {
  std::normal_distribution<double> noise(0.0, sigma);
  for (int y = 0; y < image.height; y++) {
    uint8_t *row = image.row(y);
    for (int x = 0; x < image.width; x++) row[x] = to_grey(row[x] + noise(rng));
  }
}

}  // namespace synthetic
