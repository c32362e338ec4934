// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The synthetic scene: determinism and its projection geometry, checked
// against positions computed by hand from the pinhole model; its noise pass
// against the C library's deviates.

#include <glib.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "reldisp-scene.h"
#include "scene-noise.hpp"

namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;

struct Scene {
  ReldispScene *handle;
  explicit Scene(const ReldispSceneParams &p) {
    const char *why = nullptr;
    handle = reldisp_scene_new(&p, &why);
    if (!handle) g_error("scene: %s", why);
  }
  ~Scene() { reldisp_scene_free(handle); }
  Scene(const Scene &) = delete;
  Scene &operator=(const Scene &) = delete;
};

ReldispSceneParams stand_at(double distance) {
  ReldispSceneParams p;
  reldisp_scene_params_init_defaults(&p);
  p.scenario = RELDISP_SCENARIO_STAND;
  p.distance = distance;
  return p;
}

void render(Scene &s, ReldispCamera view, double t, std::vector<uint8_t> &luma,
            std::vector<uint8_t> &surface) {
  luma.assign(kWidth * kHeight, 0);
  surface.assign(kWidth * kHeight, 0);
  g_assert_cmpint(
      reldisp_scene_render(s.handle, view, t, kWidth, kHeight, luma.data(),
                           kWidth, surface.data(), kWidth),
      ==, RELDISP_OK);
}

void test_deterministic() {
  ReldispSceneParams p;
  reldisp_scene_params_init_defaults(&p);
  p.noise = 3.0;
  p.flicker = 0.2;
  Scene a(p), b(p);
  std::vector<uint8_t> la, sa, lb, sb, other, so;
  render(a, RELDISP_CAMERA_LEFT, 1.5, la, sa);
  render(b, RELDISP_CAMERA_RIGHT, 0.2, other, so);  // b has rendered before
  render(b, RELDISP_CAMERA_LEFT, 1.5, lb, sb);
  g_assert_true(la == lb);
  g_assert_true(sa == sb);
  render(a, RELDISP_CAMERA_RIGHT, 1.5, other, so);
  g_assert_false(la == other);
  render(a, RELDISP_CAMERA_LEFT, 1.5 + 1.0 / 30, other, so);
  g_assert_false(la == other);
}

// Parallel cameras: a point at depth Z has disparity f * B / Z, with
// f = (W/2) / tan(HFOV/2).
void test_parallel_geometry() {
  const double f = 320.0 / std::tan(30.0 * M_PI / 180.0);
  for (double z : {1.0, 2.0, 3.5, 5.0}) {
    Scene s(stand_at(z));
    ReldispSceneTruth truth;
    g_assert_cmpint(reldisp_scene_truth(s.handle, 0.4, kWidth, kHeight, &truth),
                    ==, RELDISP_OK);
    g_assert_cmpint(truth.n_figures, ==, 1);
    const double expected = f * 0.08 / z;
    g_assert_cmpfloat_with_epsilon(truth.figures[0].disparity, expected, 1e-9);
    g_assert_cmpfloat_with_epsilon(truth.figures[0].leftmost_disparity,
                                   expected, 1e-9);
    g_assert_cmpfloat_with_epsilon(truth.figures[0].depth, z, 1e-12);
    g_assert_cmpfloat_with_epsilon(reldisp_scene_focal_length(s.handle, 640), f,
                                   1e-9);

    // The rendered silhouette sits where the truth says: the first figure
    // column on the figure's widest row, in both views.
    std::vector<uint8_t> luma, surface;
    for (int view = 0; view < 2; view++) {
      render(s, static_cast<ReldispCamera>(view), 0.4, luma, surface);
      int first = kWidth;
      for (int y = 0; y < kHeight; y++)
        for (int x = 0; x < kWidth; x++)
          if (surface[y * kWidth + x] == 1) first = std::min(first, x);
      // The sampled outline and pixel centres differ by under a pixel.
      g_assert_cmpfloat(std::fabs(first - truth.figures[0].leftmost_x[view]),
                        <=, 1.0);
    }
  }
}

// Toe-in: each camera turns c/2 toward the other.  A point straight ahead at
// depth Z projects, in the left camera, at x_c = (B/2) cos(c/2) - Z sin(c/2),
// z_c = (B/2) sin(c/2) + Z cos(c/2); the right view is its mirror image.
void test_convergence_geometry() {
  const double f = 320.0 / std::tan(30.0 * M_PI / 180.0);
  const double c = 2.0 * M_PI / 180.0 / 2;
  for (double z : {1.0, 3.0}) {
    ReldispSceneParams p = stand_at(z);
    p.convergence = 2.0;
    Scene s(p);
    ReldispSceneTruth truth;
    reldisp_scene_truth(s.handle, 0.0, kWidth, kHeight, &truth);
    const double xc = 0.04 * std::cos(c) - z * std::sin(c);
    const double zc = 0.04 * std::sin(c) + z * std::cos(c);
    g_assert_cmpfloat_with_epsilon(truth.figures[0].disparity, 2 * f * xc / zc,
                                   1e-9);
    // Convergent cameras lower every disparity (it may turn negative).
    g_assert_cmpfloat(truth.figures[0].disparity, <, f * 0.08 / z);
  }
}

// vertical-shift moves the right view down by that many pixels.
void test_vertical_shift() {
  ReldispSceneParams p = stand_at(2.0);
  p.vertical_shift = 6.0;
  Scene s(p);
  std::vector<uint8_t> luma, surface;
  int tops[2];
  for (int view = 0; view < 2; view++) {
    render(s, static_cast<ReldispCamera>(view), 0.0, luma, surface);
    tops[view] = -1;
    for (int y = 0; y < kHeight && tops[view] < 0; y++)
      for (int x = 0; x < kWidth; x++)
        if (surface[y * kWidth + x] == 1) {
          tops[view] = y;
          break;
        }
  }
  g_assert_cmpint(tops[1] - tops[0], ==, 6);
}

void test_scenarios_move() {
  for (ReldispScenario sc : {RELDISP_SCENARIO_WALK, RELDISP_SCENARIO_ROTATE,
                             RELDISP_SCENARIO_STAND, RELDISP_SCENARIO_TWO}) {
    ReldispSceneParams p;
    reldisp_scene_params_init_defaults(&p);
    p.scenario = sc;
    Scene s(p);
    ReldispSceneTruth a, b;
    reldisp_scene_truth(s.handle, 1.0, kWidth, kHeight, &a);
    reldisp_scene_truth(s.handle, 1.5, kWidth, kHeight, &b);
    g_assert_cmpint(a.n_figures, ==, sc == RELDISP_SCENARIO_TWO ? 2 : 1);
    std::vector<uint8_t> la, sa, lb, sb;
    render(s, RELDISP_CAMERA_LEFT, 1.0, la, sa);
    render(s, RELDISP_CAMERA_LEFT, 1.0 + 1.0 / 30, lb, sb);
    g_assert_false(la == lb);
    if (sc == RELDISP_SCENARIO_WALK)
      g_assert_cmpfloat(std::fabs(a.figures[0].depth - b.figures[0].depth), >,
                        0.1);
    if (sc == RELDISP_SCENARIO_ROTATE)
      // Turning shoulders: one side nearer, the other farther.
      g_assert_cmpfloat((a.figures[0].leftmost_depth - 1.0) *
                            (a.figures[0].rightmost_depth - 1.0),
                        <, 0.0);
  }
}

void test_bad_arguments() {
  ReldispSceneParams p;
  reldisp_scene_params_init_defaults(&p);
  const char *why = nullptr;
  ReldispSceneParams bad = p;
  bad.baseline = 0;
  g_assert_null(reldisp_scene_new(&bad, &why));
  g_assert_nonnull(strstr(why, "baseline"));
  bad = p;
  bad.hfov = 180;
  g_assert_null(reldisp_scene_new(&bad, &why));
  bad = p;
  bad.scenario = static_cast<ReldispScenario>(42);
  g_assert_null(reldisp_scene_new(&bad, &why));
  Scene s(p);
  uint8_t pixel[4];
  g_assert_cmpint(reldisp_scene_render(s.handle, RELDISP_CAMERA_LEFT, 0, 2, 2,
                                       pixel, 1, nullptr, 0),
                  ==, RELDISP_ERROR_INVALID_ARGUMENT);
  g_assert_cmpint(reldisp_scene_render(s.handle, RELDISP_CAMERA_LEFT, NAN, 2, 2,
                                       pixel, 2, nullptr, 0),
                  ==, RELDISP_ERROR_INVALID_ARGUMENT);
  g_assert_cmpint(reldisp_scene_render(nullptr, RELDISP_CAMERA_LEFT, 0, 2, 2,
                                       pixel, 2, nullptr, 0),
                  ==, RELDISP_ERROR_INVALID_ARGUMENT);
  g_assert_cmpint(reldisp_scene_render(s.handle, RELDISP_CAMERA_LEFT, 0, 2, 2,
                                       pixel, 2, nullptr, 0),
                  ==, RELDISP_OK);
}

// The row pass gives noisy_grey()'s grey levels exactly: on brightnesses
// across and beyond 0..255, and in each row on a pixel whose noise puts it
// on a rounding boundary, which only the C library's deviate settles.
void test_noise_rows_exact() {
  namespace noise = reldisp::scene_noise;
  constexpr int kRow = 640, kRows = 1500;
  std::vector<float> clean(kRow);
  std::vector<uint8_t> row(kRow);
  int differing = 0;
  for (int r = 0; r < kRows; r++) {
    const uint64_t frame_key = noise::splitmix(static_cast<uint64_t>(r));
    const uint64_t first = static_cast<uint64_t>(r) * 997;
    auto key_of = [&](int x) { return noise::pixel_key(frame_key, first + x); };
    for (int x = 0; x < kRow; x++)
      clean[x] = static_cast<float>(
          -20.0 + 300.0 * noise::unit(noise::splitmix(key_of(x) + 17)));
    // The sigma that brings this pixel to half a grey level above a whole
    // one.
    const int x = r % kRow;
    const double g = noise::gaussian(key_of(x));
    const double whole = std::round(clean[x]) + (g > 0 ? 2 : -2);
    const double sigma = (whole + 0.5 - clean[x]) / g;
    noise::noisy_row(clean.data(), 1.0, sigma, frame_key, first, kRow,
                     row.data());
    for (int k = 0; k < kRow; k++)
      differing += row[k] != noise::noisy_grey(clean[k], sigma, key_of(k));
  }
  g_test_message("%d pixels, %d on a rounding boundary: %d differing",
                 kRows * kRow, kRows, differing);
  g_assert_cmpint(differing, ==, 0);
  g_assert_cmpint(noise::grey_level(NAN), ==, 0);
  g_assert_cmpint(noise::grey_level(-0.6), ==, 0);
  g_assert_cmpint(noise::grey_level(2.5), ==, 3);
  g_assert_cmpint(noise::grey_level(2.4999999), ==, 2);
  g_assert_cmpint(noise::grey_level(254.5), ==, 255);
  g_assert_cmpint(noise::grey_level(1e300), ==, 255);
}

}  // namespace

int main(int argc, char **argv) {
  g_test_init(&argc, &argv, nullptr);
  g_test_add_func("/scene/deterministic", test_deterministic);
  g_test_add_func("/scene/parallel-geometry", test_parallel_geometry);
  g_test_add_func("/scene/convergence-geometry", test_convergence_geometry);
  g_test_add_func("/scene/vertical-shift", test_vertical_shift);
  g_test_add_func("/scene/scenarios-move", test_scenarios_move);
  g_test_add_func("/scene/bad-arguments", test_bad_arguments);
  g_test_add_func("/scene/noise-rows-exact", test_noise_rows_exact);
  return g_test_run();
}
