// SPDX-License-Identifier: LGPL-2.1-or-later
//
// How often sensor noise alone reads as motion: a static textured scene at
// 320x240 with Gaussian noise, through the core with a given noise_factor.
//
//   noise-probe SIGMA NOISE_FACTOR FRAMES

#include <cstdio>
#include <cstdlib>

#include "reldisp-core.h"
#include "synthetic-stereo.hpp"

int main(int argc, char **argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s SIGMA NOISE_FACTOR FRAMES\n", argv[0]);
    return 2;
  }
  const double sigma = std::atof(argv[1]);
  const int frames = std::atoi(argv[3]);
  ReldispParams p;
  reldisp_params_init_defaults(&p);
  p.noise_factor = std::atof(argv[2]);
  const char *why = nullptr;
  ReldispAnalyzer *a = reldisp_analyzer_new(&p, &why);
  if (!a) {
    std::fprintf(stderr, "%s\n", why);
    return 2;
  }
  const int w = 320, h = 240;
  synthetic::Texture wall(3, 120, 50, 8);
  synthetic::Image clean(w, h);
  synthetic::render(clean, &wall, 0, {0, 0, 0, 0}, nullptr, 0);
  std::mt19937 rng(1);
  int motion = 0, valid = 0;
  double threshold = 0;
  for (int f = 0; f < frames; f++) {
    synthetic::Image l = clean, r = clean;
    synthetic::add_noise(l, sigma, rng);
    synthetic::add_noise(r, sigma, rng);
    const ReldispPlane pl{l.pixels.data(), w, h, l.stride};
    const ReldispPlane pr{r.pixels.data(), w, h, r.stride};
    ReldispResult res;
    reldisp_analyzer_process(a, &pl, &pr, f * 33333333LL, &res);
    motion += res.cameras[0].motion + res.cameras[1].motion;
    threshold = res.cameras[0].threshold;
    for (uint32_t i = 0; i < res.n_objects; i++) valid += res.objects[i].valid;
  }
  reldisp_analyzer_free(a);
  std::printf("noise sigma %.1f, noise_factor %.1f: %d of %d camera-frames "
              "with motion, %d of %d stereo frames valid, threshold %.2f\n",
              sigma, p.noise_factor, motion, 2 * frames, valid, frames,
              threshold);
  return 0;
}
