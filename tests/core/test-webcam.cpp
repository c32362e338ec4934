// SPDX-License-Identifier: LGPL-2.1-or-later
//
// What webcams do to the pictures, in the core: a barrel lens (k1), and
// the blocky, heavy-tailed noise of compressed video on a still scene; and
// the picture evidence that real pictures are checked with.

#include <glib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "patch-agreement.hpp"
#include "reldisp-core.h"
#include "reldisp-scene.h"
#include "scene-truth.hpp"

namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr double kFps = 30.0;
constexpr double kBarrel = -0.2;
constexpr double kBlockStepScale = 1.0;  // grey levels

struct LensErrors {
  int outer = 0;  // valid objects reaching the outer fifth of the picture
  double median = 0.0;
  // Of them, those whose two pairs stand: the barrel shrinks the outer
  // one's disparity more, and pairs too far apart for one mover leave only
  // the nearer standing.
  int both_pairs = 0;
};

// The sideways walker through two barrel lenses, measured with params.
LensErrors play_through_lens(const ReldispParams &params) {
  ReldispSceneParams sp;
  reldisp_scene_params_init_defaults(&sp);
  sp.scenario = RELDISP_SCENARIO_SIDEWAYS;
  sp.noise = 1.0;
  sp.distortion = kBarrel;
  ReldispScene *scene = reldisp_scene_new(&sp, nullptr);
  ReldispAnalyzer *analyzer = reldisp_analyzer_new(&params, nullptr);
  g_assert_nonnull(scene);
  g_assert_nonnull(analyzer);
  RenderedPair views(kWidth, kHeight);
  std::vector<double> errors;
  int both_pairs = 0;
  for (int i = 0; i < 150; i++) {
    const double t = i / kFps;
    ReldispResult result;
    views.analyse(scene, analyzer, t, std::llround(t * 1e9), result);
    if (result.n_objects == 0 || !result.objects[0].valid) continue;
    const ReldispObject &o = result.objects[0];
    // The left view's box, through the lens: within the middle three
    // fifths the lens changes little.
    if (o.left.x0 > 0.2 * kWidth && o.left.x1 < 0.8 * kWidth) continue;
    ReldispSceneTruth truth;
    g_assert_cmpint(reldisp_scene_truth(scene, t, kWidth, kHeight, &truth), ==,
                    RELDISP_OK);
    errors.push_back(
        std::fabs(o.raw_disparity - truth_disparity(o, truth.figures[0])));
    both_pairs += o.leftmost_valid && o.rightmost_valid;
  }
  LensErrors e;
  e.outer = static_cast<int>(errors.size());
  e.both_pairs = both_pairs;
  if (!errors.empty()) e.median = median_error(errors);
  reldisp_analyzer_free(analyzer);
  reldisp_scene_free(scene);
  return e;
}

ReldispParams camera_params() {
  ReldispParams p;
  reldisp_params_init_defaults(&p);
  p.baseline = 0.08;
  p.hfov = 60.0;
  return p;
}

// k1 brings the extremities near the edges back to where a pinhole camera
// sees them; without it the barrel shrinks their disparity, the outer
// extremity's more than the inner one's.
void test_barrel_lens() {
  ReldispParams plain = camera_params();
  ReldispParams corrected = camera_params();
  corrected.k1 = kBarrel;
  const LensErrors without = play_through_lens(plain);
  const LensErrors with = play_through_lens(corrected);
  g_test_message(
      "outer fifth: %d objects (%d on both pairs), median error %.3f px with "
      "k1; %d objects (%d on both pairs), %.3f px without",
      with.outer, with.both_pairs, with.median, without.outer,
      without.both_pairs, without.median);
  g_assert_cmpint(with.outer, >=, 20);
  g_assert_cmpfloat(with.median, <=, 0.5);
  g_assert_cmpint(with.both_pairs * 10, >=, with.outer * 9);
  // Without it the outer pair reads too near a disparity for the inner
  // one in most frames: one pair stands, the confidence drops.
  g_assert_cmpint(without.both_pairs * 2, <, without.outer);
  g_assert_cmpfloat(without.median, >, with.median);
}

void test_lens_needs_hfov() {
  ReldispParams p;
  reldisp_params_init_defaults(&p);
  p.k1 = -0.1;
  const char *why = nullptr;
  g_assert_cmpint(reldisp_params_validate(&p, &why), ==,
                  RELDISP_ERROR_INVALID_PARAMS);
  g_assert_nonnull(strstr(why, "hfov"));
  p.hfov = 60.0;
  g_assert_cmpint(reldisp_params_validate(&p, &why), ==, RELDISP_OK);
  p.k2 = 1.5;
  g_assert_cmpint(reldisp_params_validate(&p, &why), ==,
                  RELDISP_ERROR_INVALID_PARAMS);
}

// A still scene whose frames change as a codec's do: whole 8x8 blocks
// shift by a heavy-tailed step each frame, over independent sensor noise.
// Nothing moves, so no object may be reported.
void test_blocky_noise_is_not_motion() {
  ReldispSceneParams sp;
  reldisp_scene_params_init_defaults(&sp);
  sp.scenario = RELDISP_SCENARIO_STILL;
  sp.distance = 2.0;
  ReldispScene *scene = reldisp_scene_new(&sp, nullptr);
  g_assert_nonnull(scene);
  std::vector<uint8_t> base[2], frame[2];
  for (int c = 0; c < 2; c++) {
    base[c].resize(kWidth * kHeight);
    frame[c].resize(kWidth * kHeight);
    g_assert_cmpint(
        reldisp_scene_render(scene, static_cast<ReldispCamera>(c), 0.0, kWidth,
                             kHeight, base[c].data(), kWidth, nullptr, 0),
        ==, RELDISP_OK);
  }
  ReldispParams params = camera_params();
  ReldispAnalyzer *analyzer = reldisp_analyzer_new(&params, nullptr);
  std::mt19937 rng(7);
  std::normal_distribution<double> pixel(0.0, 1.0);
  // Laplace-distributed steps (an exponential magnitude with a random
  // sign), scaled like jpegenc quality 50 of this scene with sensor noise
  // 2: a 4x4 block's mean |difference| spreads by about 1 level.  The tail
  // is heavier than jpegenc's: a frame's largest block lies some 9 spreads
  // out, against 5.  (Student's t with 3 degrees of freedom, heavier still,
  // does make false objects.)
  std::exponential_distribution<double> magnitude(1.0 / kBlockStepScale);
  std::bernoulli_distribution sign(0.5);
  int reported = 0, moving_frames = 0;
  for (int i = 0; i < 300; i++) {
    for (int c = 0; c < 2; c++) {
      for (int by = 0; by < kHeight; by += 8)
        for (int bx = 0; bx < kWidth; bx += 8) {
          const double step = (sign(rng) ? 1 : -1) * magnitude(rng);
          for (int y = by; y < by + 8; y++)
            for (int x = bx; x < bx + 8; x++) {
              const size_t k = static_cast<size_t>(y) * kWidth + x;
              const double v = base[c][k] + step + pixel(rng);
              frame[c][k] =
                  static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
            }
        }
    }
    const ReldispPlane pl{frame[0].data(), kWidth, kHeight, kWidth};
    const ReldispPlane pr{frame[1].data(), kWidth, kHeight, kWidth};
    ReldispResult result;
    g_assert_cmpint(
        reldisp_analyzer_process(analyzer, &pl, &pr,
                                 static_cast<int64_t>(i * 1e9 / kFps), &result),
        ==, RELDISP_OK);
    moving_frames += result.cameras[0].motion || result.cameras[1].motion;
    for (uint32_t k = 0; k < result.n_objects; k++)
      reported += result.objects[k].valid;
  }
  g_test_message("blocky noise: %d frames with motion, %d valid objects",
                 moving_frames, reported);
  // Single blocks may pass as motion in one camera; no object may come of
  // them.
  g_assert_cmpint(reported, ==, 0);
  reldisp_analyzer_free(analyzer);
  reldisp_scene_free(scene);
}

// The picture evidence (the pictures, and the frame differences at
// extremities) reads only inside both pictures, whatever boxes,
// disparities and offsets it is given (the sanitizer runs check the reads;
// the pictures are allocated to their exact size).
void test_agreement_stays_inside() {
  const int w = 97, h = 61;
  std::vector<uint8_t> left(w * h), right(w * h), left_before(w * h),
      right_before(w * h);
  std::mt19937 rng(3);
  for (std::vector<uint8_t> *picture :
       {&left, &right, &left_before, &right_before})
    for (uint8_t &v : *picture) v = static_cast<uint8_t>(rng());
  const reldisp::StereoViews views{
      {left.data(), w, h, w},
      {right.data(), w, h, w},
      {{left.data(), w, left_before.data(), w, w, h},
       {right.data(), w, right_before.data(), w, w, h}}};
  std::uniform_real_distribution<double> position(-40.0, 140.0);
  int measured = 0;
  for (int i = 0; i < 20000; i++) {
    ReldispRegion box{};
    box.x0 = position(rng);
    box.x1 = box.x0 + position(rng) + 40.0;
    box.y0 = position(rng);
    box.y1 = box.y0 + position(rng) + 40.0;
    const reldisp::Agreement a = reldisp::patch_agreement(
        views, box, position(rng) - 50.0, (position(rng) - 50.0) / 4.0);
    if (std::isfinite(a.correlation)) {
      g_assert_cmpfloat(a.correlation, <=, 1.0 + 1e-9);
      g_assert_cmpint(std::abs(a.shift), <=, reldisp::kAgreementSearch);
      measured++;
    }
  }
  // Some of the boxes were measured, not all refused as outside.
  g_assert_cmpint(measured, >, 100);

  // The frame differences at extremities, likewise.
  measured = 0;
  for (int i = 0; i < 20000; i++) {
    const double y0 = position(rng);
    const reldisp::Agreement a = reldisp::extremity_agreement(
        views, i % 2, position(rng), position(rng) - 20.0, y0,
        y0 + position(rng) + 40.0, (position(rng) - 50.0) / 4.0);
    if (std::isfinite(a.correlation)) {
      g_assert_cmpfloat(a.correlation, <=, 1.0 + 1e-9);
      g_assert_cmpint(std::abs(a.shift), <=, reldisp::kExtremitySearch);
      g_assert_cmpfloat(std::fabs(a.peak - a.shift), <=, 0.5);
      measured++;
    }
  }
  g_assert_cmpint(measured, >, 100);
}

// The pictures at an extremity place its disparity between the pixels:
// a texture seen d px apart, d a fraction of a pixel off the pair's
// rounded disparity (or a whole pixel and a fraction), is found within
// kPeakTolerance px of d.
void test_extremity_peak() {
  constexpr double kPeakTolerance = 0.15;
  const int w = 160, h = 48;
  auto texture = [](double x, double y) {
    return 128.0 + 40.0 * std::sin(0.61 * x + 0.13 * y) +
           30.0 * std::sin(1.37 * x - 0.41 * y) +
           20.0 * std::sin(0.23 * x + 0.71 * y);
  };
  std::vector<uint8_t> left(w * h), right(w * h);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      left[y * w + x] = static_cast<uint8_t>(std::lround(texture(x, y)));
  const int pair_disparity = 20;
  for (double d = pair_disparity - 1.4; d <= pair_disparity + 1.4; d += 0.2) {
    // The left picture's point x is the right picture's x - d.
    for (int y = 0; y < h; y++)
      for (int x = 0; x < w; x++)
        right[y * w + x] = static_cast<uint8_t>(std::lround(texture(x + d, y)));
    const reldisp::StereoViews views{
        {left.data(), w, h, w},
        {right.data(), w, h, w},
        {{left.data(), w, left.data(), w, w, h},
         {right.data(), w, right.data(), w, w, h}}};
    for (int side = 0; side < 2; side++) {
      const double left_x = 80.0;
      const reldisp::Agreement a = reldisp::extremity_agreement(
          views, side, left_x, left_x - pair_disparity, 8.0, 40.0, 0.0);
      g_assert_true(std::isfinite(a.correlation));
      const double found = pair_disparity - a.peak;
      g_test_message("d %.1f, side %d: shift %d, found %.3f", d, side, a.shift,
                     found);
      g_assert_cmpfloat(std::fabs(found - d), <=, kPeakTolerance);
      g_assert_cmpfloat(std::fabs(a.peak - a.shift), <=, 0.5);
    }
  }
}

}  // namespace

int main(int argc, char **argv) {
  g_test_init(&argc, &argv, nullptr);
  g_test_add_func("/webcam/barrel-lens", test_barrel_lens);
  g_test_add_func("/webcam/lens-needs-hfov", test_lens_needs_hfov);
  g_test_add_func("/webcam/blocky-noise", test_blocky_noise_is_not_motion);
  g_test_add_func("/webcam/agreement-bounds", test_agreement_stays_inside);
  g_test_add_func("/webcam/extremity-peak", test_extremity_peak);
  return g_test_run();
}
