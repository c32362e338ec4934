// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Scene benchmark: what reldisptestsrc and the statistical tests pay per
// rendered frame, per scenario, without and with sensor noise; and the
// noise pass against its reference, the C library's deviate per pixel
// (scene_noise::noisy_grey()), interleaved in each repetition so that the
// ratio holds on a noisy machine.
//
//   bench-scene [--reps N] [--frames N] [--size WxH]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "reldisp-scene.h"
#include "scene-noise.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Scenario {
  const char *name;
  ReldispScenario scenario;
};

constexpr Scenario kScenarios[] = {
    {"walk", RELDISP_SCENARIO_WALK},   {"stand", RELDISP_SCENARIO_STAND},
    {"two", RELDISP_SCENARIO_TWO},     {"still", RELDISP_SCENARIO_STILL},
    {"crowd", RELDISP_SCENARIO_CROWD},
};

// ms per frame of `frames` renders (both views in turn) at 1/30 s steps.
double render_ms(ReldispScene *scene, int frames, int width, int height,
                 std::vector<uint8_t> &luma) {
  const Clock::time_point t0 = Clock::now();
  for (int f = 0; f < frames; f++)
    if (reldisp_scene_render(scene, static_cast<ReldispCamera>(f & 1), f / 30.0,
                             width, height, luma.data(), width, nullptr,
                             0) != RELDISP_OK) {
      std::fprintf(stderr, "bench-scene: %s\n",
                   reldisp_scene_last_error(scene));
      std::exit(1);
    }
  return ms_since(t0) / frames;
}

}  // namespace

int main(int argc, char **argv) {
  int reps = 5, frames = 30, width = 640, height = 480;
  for (int i = 1; i < argc; i++) {
    if (i + 1 < argc && !std::strcmp(argv[i], "--reps")) {
      reps = std::max(1, std::atoi(argv[++i]));
    } else if (i + 1 < argc && !std::strcmp(argv[i], "--frames")) {
      frames = std::max(1, std::atoi(argv[++i]));
    } else if (i + 1 < argc && !std::strcmp(argv[i], "--size")) {
      if (std::sscanf(argv[++i], "%dx%d", &width, &height) != 2 || width < 16 ||
          height < 16 || width > RELDISP_MAX_FRAME_SIDE ||
          height > RELDISP_MAX_FRAME_SIDE) {
        std::fprintf(stderr, "bench-scene: --size takes WxH, 16x16 or more\n");
        return 2;
      }
    } else {
      std::fprintf(stderr,
                   "usage: bench-scene [--reps N] [--frames N] [--size WxH]\n");
      return 2;
    }
  }
  std::vector<uint8_t> luma(static_cast<size_t>(width) * height);

  std::printf("%dx%d, %d repetitions of %d frames\n", width, height, reps,
              frames);
  std::printf(
      "| scenario | ms/frame, no noise | noise 2 |\n| --- | --- | --- |\n");
  for (const Scenario &s : kScenarios) {
    std::vector<double> quiet, noisy;
    ReldispScene *scenes[2];
    for (int k = 0; k < 2; k++) {
      ReldispSceneParams p;
      reldisp_scene_params_init_defaults(&p);
      p.scenario = s.scenario;
      p.noise = k == 0 ? 0.0 : 2.0;
      const char *why = nullptr;
      scenes[k] = reldisp_scene_new(&p, &why);
      if (!scenes[k]) {
        std::fprintf(stderr, "bench-scene: %s\n", why);
        return 1;
      }
      render_ms(scenes[k], 2, width, height, luma);  // the wall, cast once
    }
    for (int r = 0; r < reps; r++) {
      quiet.push_back(render_ms(scenes[0], frames, width, height, luma));
      noisy.push_back(render_ms(scenes[1], frames, width, height, luma));
    }
    std::printf("| %s | %.2f | %.2f |\n", s.name, median(quiet), median(noisy));
    for (ReldispScene *scene : scenes) reldisp_scene_free(scene);
  }

  // The noise pass alone, on a mid-grey frame.
  namespace noise = reldisp::scene_noise;
  const std::vector<float> clean(luma.size(), 118.0f);
  std::vector<double> row_ms, reference_ms;
  unsigned checksum = 0;
  for (int r = 0; r < reps; r++) {
    Clock::time_point t0 = Clock::now();
    for (int f = 0; f < frames; f++)
      for (int y = 0; y < height; y++) {
        const size_t first = static_cast<size_t>(y) * width;
        noise::noisy_row(clean.data() + first, 1.0, 2.0, noise::splitmix(f),
                         first, width, luma.data() + first);
      }
    row_ms.push_back(ms_since(t0) / frames);
    checksum += luma[luma.size() / 2];
    t0 = Clock::now();
    for (int f = 0; f < frames; f++)
      for (size_t i = 0; i < luma.size(); i++)
        luma[i] = noise::noisy_grey(clean[i], 2.0,
                                    noise::pixel_key(noise::splitmix(f), i));
    reference_ms.push_back(ms_since(t0) / frames);
    checksum += luma[luma.size() / 2];
  }
  std::printf(
      "noise pass %.2f ms/frame, per pixel with the C library %.2f ms: "
      "%.2fx faster (checksum %u)\n",
      median(row_ms), median(reference_ms),
      median(reference_ms) / median(row_ms), checksum);
  return 0;
}
