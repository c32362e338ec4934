// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Prints what the core measures, to tell whether a change that should only
// make it faster changed any result: every region (box, moving pixels) of
// the five scenes at five merge distances over 40 frames, and the gain,
// noise and shift over 81 brightness steps around 1.  Run it before and
// after the change and compare the two outputs.
//
//   region-dump > before.txt   (then, after the change)
//   region-dump | diff before.txt -

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "reldisp-core.h"
#include "reldisp-scene.h"

namespace {

void dump_regions() {
  // 150 blocks across: not a multiple of 64, so the grid's last word is
  // partly used.
  const int width = 600, height = 360;
  for (int scenario = 0; scenario < 5; scenario++) {
    for (int merge : {0, 8, 16, 64, 256}) {
      ReldispSceneParams scene_params;
      reldisp_scene_params_init_defaults(&scene_params);
      scene_params.scenario = static_cast<ReldispScenario>(scenario);
      scene_params.noise = 3;
      const char *why = nullptr;
      ReldispScene *scene = reldisp_scene_new(&scene_params, &why);
      ReldispParams params;
      reldisp_params_init_defaults(&params);
      params.merge_distance = merge;
      ReldispAnalyzer *analyzer = reldisp_analyzer_new(&params, &why);
      if (!scene || !analyzer) {
        std::fprintf(stderr, "region-dump: %s\n", why ? why : "failed");
        return;
      }
      std::vector<uint8_t> left(width * height), right(width * height);
      for (int frame = 0; frame < 40; frame++) {
        reldisp_scene_render(scene, RELDISP_CAMERA_LEFT, frame / 30.0, width,
                             height, left.data(), width, nullptr, 0);
        reldisp_scene_render(scene, RELDISP_CAMERA_RIGHT, frame / 30.0, width,
                             height, right.data(), width, nullptr, 0);
        const ReldispPlane l{left.data(), width, height, width};
        const ReldispPlane r{right.data(), width, height, width};
        ReldispResult result;
        reldisp_analyzer_process(analyzer, &l, &r, frame * 33333333LL, &result);
        std::printf("%d %d %d:", scenario, merge, frame);
        for (int c = 0; c < 2; c++)
          for (uint32_t i = 0; i < result.n_regions[c]; i++) {
            const ReldispRegion &g = result.regions[c][i];
            std::printf(" %.3f,%.3f,%.3f,%.3f,%u", g.x0, g.x1, g.y0, g.y1,
                        g.moving_pixels);
          }
        std::printf("\n");
      }
      reldisp_analyzer_free(analyzer);
      reldisp_scene_free(scene);
    }
  }
}

void dump_brightness() {
  const int width = 320, height = 240;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> level(20, 240);
  std::normal_distribution<double> noise(0.0, 1.5);
  std::vector<uint8_t> before(width * height), after(width * height);
  for (uint8_t &v : before) v = static_cast<uint8_t>(level(rng));
  for (int step = 0; step <= 80; step++) {
    const double gain = 0.988 + 0.0003 * step;
    for (size_t k = 0; k < after.size(); k++)
      after[k] = static_cast<uint8_t>(std::fmin(
          255.0, std::fmax(0.0, std::round(before[k] * gain + noise(rng)))));
    ReldispAnalyzer *analyzer = reldisp_analyzer_new(nullptr, nullptr);
    const ReldispPlane a{before.data(), width, height, width};
    const ReldispPlane b{after.data(), width, height, width};
    ReldispResult result;
    reldisp_analyzer_process(analyzer, &a, &a, 0, &result);
    reldisp_analyzer_process(analyzer, &b, &b, 33333333, &result);
    const ReldispCameraMotion &m = result.cameras[RELDISP_CAMERA_LEFT];
    std::printf("gain %.4f: %.6f noise %.6f shift %.6f change %d\n", gain,
                m.brightness_gain, m.noise_sigma, m.brightness_shift,
                m.brightness_change);
    reldisp_analyzer_free(analyzer);
  }
}

}  // namespace

int main() {
  dump_regions();
  dump_brightness();
  return 0;
}
