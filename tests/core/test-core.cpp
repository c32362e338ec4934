// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Tests of the core library on synthetic frames with known geometry.

#include <glib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "reldisp-core.h"
#include "synthetic-stereo.hpp"

using synthetic::Image;
using synthetic::Rect;
using synthetic::Texture;

namespace {

// Sub-pixel extremities of a clean edge: the requirement.
constexpr double kEdgeTolerance = 0.25;
// Median disparity error on shifted textures: the requirement.
constexpr double kDisparityTolerance = 0.25;
// The reference below accumulates in double over the full 2D kernel; the
// core filters separably in 16-bit fixed point, rounding to 1/4 grey level
// between the passes.  A pixel within that rounding of the threshold may
// flip, which moves a half-plateau crossing by a few hundredths of a pixel.
constexpr double kReferenceTolerance = 0.05;

constexpr int64_t kFrameNs = 33333333;

ReldispPlane plane_of(const Image &image) {
  return {image.pixels.data(), image.width, image.height, image.stride};
}

struct Analyzer {
  ReldispAnalyzer *handle;
  explicit Analyzer(const ReldispParams *params = nullptr) {
    const char *why = nullptr;
    handle = reldisp_analyzer_new(params, &why);
    g_assert_nonnull(handle);
  }
  ~Analyzer() { reldisp_analyzer_free(handle); }
  Analyzer(const Analyzer &) = delete;
  Analyzer &operator=(const Analyzer &) = delete;

  ReldispResult process(const Image &left, const Image &right, int64_t ts) {
    ReldispResult result;
    const ReldispPlane l = plane_of(left);
    const ReldispPlane r = plane_of(right);
    const ReldispStatus status =
        reldisp_analyzer_process(handle, &l, &r, ts, &result);
    if (status != RELDISP_OK)
      g_error("process failed: %s", reldisp_analyzer_last_error(handle));
    return result;
  }
};

double median(std::vector<double> values) {
  g_assert_false(values.empty());
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// ---------------------------------------------------------------------------
// An independent, straightforward reference of the per-camera steps: whole
// images in double, a direct 2D convolution, explicit profiles.

struct ReferenceBox {
  bool motion;
  double x0, y0, x1, y1;
  long moving;
};

// The filter as specified: a Gaussian sampled within 2 sigma, quantised to
// 1/256 (horizontal) or 1/64 (vertical) with the centre weight taking the
// rounding so that the weights sum to one.
std::vector<double> reference_kernel(double sigma, int sum) {
  const int radius = static_cast<int>(std::ceil(2.0 * sigma));
  if (radius == 0) return {1.0};
  std::vector<double> g(2 * radius + 1), k(2 * radius + 1);
  double total = 0.0;
  for (int i = -radius; i <= radius; i++)
    total += g[i + radius] = std::exp(-(i * i) / (2.0 * sigma * sigma));
  double outer = 0.0;
  for (int i = 1; i <= radius; i++) {
    const double q = std::round(g[radius + i] / total * sum) / sum;
    k[radius + i] = k[radius - i] = q;
    outer += 2 * q;
  }
  k[radius] = 1.0 - outer;
  return k;
}

double reference_low(const std::vector<double> &mass, int first, int last,
                     int radius) {
  double plateau = 0.0;
  for (int i = first; i <= std::min(first + radius, last); i++)
    plateau = std::max(plateau, mass[i]);
  // Scan from the far side of the frame for the first entry at half plateau.
  for (int i = 0; i <= last; i++) {
    if (mass[i] >= plateau / 2) {
      if (i == 0) return 0.0;
      return i - 0.5 + (plateau / 2 - mass[i - 1]) / (mass[i] - mass[i - 1]);
    }
  }
  return first;
}

ReferenceBox reference_motion(const Image &previous, const Image &current,
                              double sigma, double threshold, int min_pixels) {
  const int w = current.width, h = current.height;
  const std::vector<double> kh = reference_kernel(sigma, 256);
  const std::vector<double> kv = reference_kernel(sigma, 64);
  const int r = static_cast<int>(kh.size() / 2);
  std::vector<double> diff(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      diff[y * w + x] = std::abs(current.row(y)[x] - previous.row(y)[x]);

  std::vector<long> column_count(w, 0), row_count(h, 0);
  std::vector<double> column_mass(w, 0.0), row_mass(h, 0.0);
  ReferenceBox box{false, 0, 0, 0, 0, 0};
  for (int y = 0; y < h; y++) {
    for (int x = 0; x < w; x++) {
      double v = 0.0;
      for (int j = -r; j <= r; j++)
        for (int i = -r; i <= r; i++) {
          const int yy = std::clamp(y + j, 0, h - 1);
          const int xx = std::clamp(x + i, 0, w - 1);
          v += kv[j + r] * kh[i + r] * diff[yy * w + xx];
        }
      if (v > threshold) {
        column_mass[x] += v;
        row_mass[y] += v;
        if (diff[y * w + x] > threshold) {
          column_count[x]++;
          row_count[y]++;
          box.moving++;
        }
      }
    }
  }
  auto extent = [&](const std::vector<long> &count,
                    const std::vector<double> &mass, double &lo, double &hi) {
    const int n = static_cast<int>(count.size());
    int first = -1, last = -1;
    for (int i = 0; i < n; i++)
      if (count[i] >= min_pixels) {
        if (first < 0) first = i;
        last = i;
      }
    if (first < 0) return false;
    lo = reference_low(mass, first, last, r + 2);
    // The high edge is the low edge of the mirrored profile.
    std::vector<double> mirrored(mass.rbegin(), mass.rend());
    hi = n - reference_low(mirrored, n - 1 - last, n - 1 - first, r + 2);
    return true;
  };
  box.motion = extent(column_count, column_mass, box.x0, box.x1) &&
               extent(row_count, row_mass, box.y0, box.y1);
  return box;
}

// ---------------------------------------------------------------------------

void test_params_defaults_and_validation() {
  ReldispParams p;
  reldisp_params_init_defaults(&p);
  const char *why = nullptr;
  g_assert_cmpint(reldisp_params_validate(&p, &why), ==, RELDISP_OK);
  g_assert_cmpstr(why, ==, "");
  g_assert_cmpint(p.threshold, ==, 0);
  g_assert_cmpfloat(p.baseline, ==, 0.0);

  struct Case {
    const char *field;
    void (*spoil)(ReldispParams &);
  } cases[] = {
      {"blur_sigma", [](ReldispParams &q) { q.blur_sigma = -1.0; }},
      {"blur_sigma", [](ReldispParams &q) { q.blur_sigma = NAN; }},
      {"threshold", [](ReldispParams &q) { q.threshold = 256; }},
      {"noise_factor", [](ReldispParams &q) { q.noise_factor = 0.0; }},
      {"min_pixels", [](ReldispParams &q) { q.min_pixels = 0; }},
      {"border_margin", [](ReldispParams &q) { q.border_margin = -1; }},
      {"vertical_tolerance",
       [](ReldispParams &q) { q.vertical_tolerance = INFINITY; }},
      {"baseline", [](ReldispParams &q) { q.baseline = -0.1; }},
      {"hfov", [](ReldispParams &q) { q.hfov = 180.0; }},
      {"hfov", [](ReldispParams &q) { q.hfov = -5.0; }},
      {"disparity_offset", [](ReldispParams &q) { q.disparity_offset = NAN; }},
      {"max_frame_gap_ns", [](ReldispParams &q) { q.max_frame_gap_ns = -1; }},
      {"hold_time", [](ReldispParams &q) { q.hold_time = -0.1; }},
      {"hold_time", [](ReldispParams &q) { q.hold_time = 2.6; }},
  };
  for (const Case &c : cases) {
    ReldispParams bad = p;
    c.spoil(bad);
    g_assert_cmpint(reldisp_params_validate(&bad, &why), ==,
                    RELDISP_ERROR_INVALID_PARAMS);
    g_assert_nonnull(strstr(why, c.field));
    g_assert_null(reldisp_analyzer_new(&bad, &why));
    g_assert_nonnull(strstr(why, c.field));

    Analyzer a;
    g_assert_cmpint(reldisp_analyzer_set_params(a.handle, &bad), ==,
                    RELDISP_ERROR_INVALID_PARAMS);
    g_assert_nonnull(strstr(reldisp_analyzer_last_error(a.handle), c.field));
    ReldispParams kept;
    reldisp_analyzer_get_params(a.handle, &kept);
    g_assert_cmpint(std::memcmp(&kept, &p, sizeof(p)), ==, 0);
  }
  g_assert_cmpint(reldisp_params_validate(nullptr, &why), ==,
                  RELDISP_ERROR_INVALID_PARAMS);
}

void test_bad_input() {
  Analyzer a;
  Image img(64, 48);
  ReldispResult result;
  const ReldispPlane good = plane_of(img);

  g_assert_cmpint(reldisp_analyzer_process(nullptr, &good, &good, 0, &result),
                  ==, RELDISP_ERROR_INVALID_ARGUMENT);
  g_assert_cmpint(reldisp_analyzer_process(a.handle, &good, &good, 0, nullptr),
                  ==, RELDISP_ERROR_INVALID_ARGUMENT);
  g_assert_cmpstr(reldisp_analyzer_last_error(a.handle), !=, "");
  g_assert_cmpstr(reldisp_analyzer_last_error(nullptr), !=, "");

  struct Case {
    ReldispPlane plane;
    const char *words;
  } cases[] = {
      {{nullptr, 64, 48, 64}, "NULL"},
      {{img.pixels.data(), 0, 48, 64}, "at least 1"},
      {{img.pixels.data(), 64, 0, 64}, "at least 1"},
      {{img.pixels.data(), -3, 48, 64}, "at least 1"},
      {{img.pixels.data(), 20000, 48, 20000}, "larger"},
      {{img.pixels.data(), 64, 1 << 20, 64}, "larger"},
      {{img.pixels.data(), 64, 48, 63}, "stride"},
  };
  for (const Case &c : cases) {
    for (int side = 0; side < 2; side++) {
      const ReldispPlane *l = side == 0 ? &c.plane : &good;
      const ReldispPlane *r = side == 0 ? &good : &c.plane;
      g_assert_cmpint(reldisp_analyzer_process(a.handle, l, r, 0, &result), ==,
                      RELDISP_ERROR_INVALID_FRAME);
      const char *message = reldisp_analyzer_last_error(a.handle);
      g_assert_nonnull(strstr(message, c.words));
      g_assert_nonnull(strstr(message, side == 0 ? "left" : "right"));
      g_assert_cmpuint(result.n_objects, ==, 0);
    }
  }

  Image other(65, 48);
  const ReldispPlane wrong = plane_of(other);
  g_assert_cmpint(reldisp_analyzer_process(a.handle, &good, &wrong, 0, &result),
                  ==, RELDISP_ERROR_SIZE_MISMATCH);
  g_assert_nonnull(strstr(reldisp_analyzer_last_error(a.handle), "64x48"));
  g_assert_nonnull(strstr(reldisp_analyzer_last_error(a.handle), "65x48"));

  uint8_t mask[64 * 48];
  g_assert_cmpint(reldisp_analyzer_process_with_masks(
                      a.handle, &good, &good, 0, mask, 10, nullptr, 0, &result),
                  ==, RELDISP_ERROR_INVALID_ARGUMENT);

  // After all of that the analyzer still works.
  g_assert_cmpint(reldisp_analyzer_process(a.handle, &good, &good, 0, &result),
                  ==, RELDISP_OK);
  g_assert_cmpint(result.state, ==, RELDISP_FRAME_FIRST);
  g_assert_cmpstr(reldisp_analyzer_last_error(a.handle), ==, "");
  g_assert_cmpstr(reldisp_status_to_string(RELDISP_ERROR_SIZE_MISMATCH), !=,
                  "unknown status");
}

void test_size_change_resets() {
  Analyzer a;
  Image small(80, 60), large(96, 72);
  ReldispResult r = a.process(small, small, 0);
  g_assert_cmpint(r.state, ==, RELDISP_FRAME_FIRST);
  r = a.process(small, small, kFrameNs);
  g_assert_cmpint(r.state, ==, RELDISP_FRAME_ANALYSED);
  r = a.process(large, large, 2 * kFrameNs);
  g_assert_cmpint(r.state, ==, RELDISP_FRAME_RESET_SIZE);
  g_assert_false(r.cameras[0].motion);
  r = a.process(large, large, 3 * kFrameNs);
  g_assert_cmpint(r.state, ==, RELDISP_FRAME_ANALYSED);
  g_assert_cmpint(r.width, ==, 96);
}

void test_time_resets() {
  Analyzer a;
  Image img(80, 60);
  a.process(img, img, 10 * kFrameNs);
  g_assert_cmpint(a.process(img, img, 11 * kFrameNs).state, ==,
                  RELDISP_FRAME_ANALYSED);
  // Backwards (a seek): differencing across it would be meaningless.
  g_assert_cmpint(a.process(img, img, 2 * kFrameNs).state, ==,
                  RELDISP_FRAME_RESET_TIME);
  g_assert_cmpint(a.process(img, img, 3 * kFrameNs).state, ==,
                  RELDISP_FRAME_ANALYSED);
  // A stall longer than max_frame_gap_ns.
  g_assert_cmpint(a.process(img, img, 3 * kFrameNs + 2000000000).state, ==,
                  RELDISP_FRAME_RESET_TIME);
  // Unknown timestamps are not checked.
  g_assert_cmpint(a.process(img, img, -1).state, ==, RELDISP_FRAME_ANALYSED);
  reldisp_analyzer_reset(a.handle);
  g_assert_cmpint(a.process(img, img, -1).state, ==, RELDISP_FRAME_FIRST);
}

// A flat frame, then the same frame with a brighter rectangle: the
// difference is exactly the rectangle, whose edges are known.
void check_edges(int width, int height, int padding, double sigma) {
  std::mt19937 rng(width * 31 + height + static_cast<int>(sigma * 10));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ReldispParams p;
  reldisp_params_init_defaults(&p);
  p.blur_sigma = sigma;
  Analyzer a(&p);
  Image before(width, height, padding), after(width, height, padding);
  synthetic::render(before, nullptr, 90.0, {0, 0, 0, 0}, nullptr, 0.0);

  for (int trial = 0; trial < 25; trial++) {
    const double x0 = 8 + unit(rng) * width * 0.3;
    const double x1 = x0 + 12 + unit(rng) * width * 0.4;
    const double y0 = 6 + unit(rng) * height * 0.3;
    const double y1 = y0 + 10 + unit(rng) * height * 0.4;
    synthetic::render(after, nullptr, 90.0, {x0, y0, x1, y1}, nullptr, 150.0);
    reldisp_analyzer_reset(a.handle);
    a.process(before, before, 0);
    const ReldispResult r = a.process(after, after, kFrameNs);
    const ReldispCameraMotion &m = r.cameras[RELDISP_CAMERA_LEFT];
    g_assert_true(m.motion);
    g_assert_cmpfloat_with_epsilon(m.x0, x0, kEdgeTolerance);
    g_assert_cmpfloat_with_epsilon(m.x1, x1, kEdgeTolerance);
    g_assert_cmpfloat_with_epsilon(m.y0, y0, kEdgeTolerance);
    g_assert_cmpfloat_with_epsilon(m.y1, y1, kEdgeTolerance);
    g_assert_false(m.left_at_border || m.right_at_border || m.top_at_border ||
                   m.bottom_at_border);
  }
}

void test_edges_at_known_positions() {
  check_edges(320, 240, 0, 1.0);
  check_edges(320, 240, 0, 0.0);
  check_edges(320, 240, 0, 2.0);
  check_edges(157, 83, 0, 1.0);
  check_edges(157, 83, 13, 1.5);
}

void test_against_reference() {
  Texture background(7, 110, 60, 9), object(8, 140, 70, 7);
  std::mt19937 rng(99);
  // A small mover is filtered at full resolution: its moving pixels are
  // counted.  A large one only in bands along its edges: its extremities
  // are still exact, its moving pixels partly estimated from the blocks.
  struct Case {
    int width, height;
    double object_width, top, bottom, step;
    long moving_tolerance_percent;
  };
  for (const Case c : {Case{157, 83, 40, 20, 70, 7.3, 0},
                       Case{400, 300, 150, 40, 260, 9.1, 10}}) {
    for (int padding : {0, 19}) {
      for (double sigma : {0.0, 1.0, 1.7}) {
        ReldispParams p;
        reldisp_params_init_defaults(&p);
        p.blur_sigma = sigma;
        p.threshold = 12;
        Analyzer a(&p);
        Image previous(c.width, c.height, padding);
        Image current(c.width, c.height, padding);
        for (int frame = 0; frame < 6; frame++) {
          const double x = 30 + c.step * frame;
          synthetic::render(current, &background, 0,
                            {x, c.top, x + c.object_width, c.bottom}, &object,
                            0);
          synthetic::add_noise(current, 2.0, rng);
          const ReldispResult r = a.process(current, current, frame * kFrameNs);
          if (frame > 0) {
            const ReferenceBox ref =
                reference_motion(previous, current, sigma, 12.0, p.min_pixels);
            const ReldispCameraMotion &m = r.cameras[0];
            g_assert_cmpint(m.motion, ==, ref.motion);
            g_assert_true(ref.motion);
            g_assert_cmpfloat_with_epsilon(m.x0, ref.x0, kReferenceTolerance);
            g_assert_cmpfloat_with_epsilon(m.x1, ref.x1, kReferenceTolerance);
            g_assert_cmpfloat_with_epsilon(m.y0, ref.y0, kReferenceTolerance);
            g_assert_cmpfloat_with_epsilon(m.y1, ref.y1, kReferenceTolerance);
            // A handful of pixels within float rounding of the threshold.
            const long off =
                std::labs(static_cast<long>(m.moving_pixels) - ref.moving);
            g_assert_cmpint(
                off, <=,
                std::max(3L, ref.moving * c.moving_tolerance_percent / 100));
          }
          previous = current;
        }
      }
    }
  }
}

// A textured object in front of a textured wall, seen by two parallel
// cameras: the object is shifted by the disparity, the wall by a smaller one.
void test_shifted_textures() {
  const int width = 320, height = 240;
  Texture wall(21, 100, 50, 10), object(22, 150, 60, 6);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (double disparity :
       {2.0, 3.4, 6.5, 10.0, 17.25, 33.0, 50.5, 75.0, 100.0}) {
    Analyzer a;
    Image left(width, height), right(width, height);
    std::vector<double> errors;
    for (int frame = 0; frame < 12; frame++) {
      // Waves left and right while the wall stays.
      const double xc = 160 + 25 * std::sin(frame * 0.7) + unit(rng);
      const double half = 30 + 8 * std::sin(frame * 1.3);
      const double top = 60 + 3 * std::cos(frame * 0.9);
      const Rect in_left{xc - half + disparity / 2, top,
                         xc + half + disparity / 2, top + 110};
      const Rect in_right{in_left.x0 - disparity, top, in_left.x1 - disparity,
                          top + 110};
      synthetic::render(left, &wall, 0, in_left, &object, 0);
      synthetic::render(right, &wall, 0, in_right, &object, 0);
      synthetic::add_noise(left, 1.0, rng);
      synthetic::add_noise(right, 1.0, rng);
      const ReldispResult r = a.process(left, right, frame * kFrameNs);
      if (frame == 0) continue;
      g_assert_cmpuint(r.n_objects, ==, 1);
      const ReldispObject &o = r.objects[0];
      g_assert_true(o.valid);
      g_assert_true(o.leftmost_valid);
      g_assert_true(o.rightmost_valid);
      errors.push_back(std::fabs(o.disparity - disparity));
      errors.push_back(std::fabs(o.leftmost_disparity - disparity));
      errors.push_back(std::fabs(o.rightmost_disparity - disparity));
      // Aligned cameras; the top and bottom edges cross a wall that differs
      // between the views, which moves their crossings a little.
      g_assert_cmpfloat(std::fabs(o.vertical_offset), <, 1.0);
    }
    const double med = median(errors);
    if (g_test_verbose())
      g_printerr("disparity %.2f: median error %.3f px\n", disparity, med);
    g_assert_cmpfloat(med, <=, kDisparityTolerance);
  }
}

// A still textured wall, width x height.
Image still_wall(int width, int height) {
  Texture wall(3, 120, 50, 8);
  Image clean(width, height);
  synthetic::render(clean, &wall, 0, {0, 0, 0, 0}, nullptr, 0);
  return clean;
}

void test_static_noise_gives_no_report() {
  const int width = 320, height = 240;
  Analyzer a;
  const Image clean = still_wall(width, height);
  std::mt19937 rng(2024);
  Image left(width, height), right(width, height);
  int valid = 0;
  for (int frame = 0; frame <= 1000; frame++) {
    left = clean;
    right = clean;
    synthetic::add_noise(left, 3.0, rng);
    synthetic::add_noise(right, 3.0, rng);
    const ReldispResult r = a.process(left, right, frame * kFrameNs);
    for (uint32_t i = 0; i < r.n_objects; i++) valid += r.objects[i].valid;
    if (frame > 0) {
      // The automatic threshold follows the noise: sigma of the difference
      // of two frames is sqrt(2) * 3.
      g_assert_cmpfloat_with_epsilon(r.cameras[0].noise_sigma, 3.0 * M_SQRT2,
                                     0.6);
    }
  }
  g_assert_cmpint(valid, ==, 0);
}

// Compressed video: a frame whose codec copied most blocks from the one
// before, coding afresh only a few (here 8 patches of 12x12 px, their
// noise new).  Measured alone it has next to no noise, and its threshold
// at the floor let the patches through as motion; it keeps the thresholds
// of the frames before, and nothing moves in any frame.
void test_copied_frame_keeps_threshold() {
  const int width = 320, height = 240;
  Analyzer a;
  const Image clean = still_wall(width, height);
  std::mt19937 rng(2026);
  Image views[2] = {Image(width, height), Image(width, height)};
  std::vector<double> thresholds;
  int regions = 0, copied_frames = 0;
  for (int frame = 0; frame <= 120; frame++) {
    const bool copied = frame % 4 == 3;
    for (Image &v : views) {
      if (copied) {
        Image fresh = clean;
        synthetic::add_noise(fresh, 3.0, rng);
        for (int k = 0; k < 8; k++) {
          const int x0 = 20 + 36 * k, y0 = 40 + 20 * (k % 4);
          for (int y = y0; y < y0 + 12; y++)
            std::memcpy(v.row(y) + x0, fresh.row(y) + x0, 12);
        }
      } else {
        v = clean;
        synthetic::add_noise(v, 3.0, rng);
      }
    }
    const ReldispResult r = a.process(views[0], views[1], frame * kFrameNs);
    if (frame == 0) continue;
    regions +=
        r.n_regions[RELDISP_CAMERA_LEFT] + r.n_regions[RELDISP_CAMERA_RIGHT];
    if (copied) {
      copied_frames++;
      g_assert_cmpfloat(r.cameras[RELDISP_CAMERA_LEFT].threshold, >=,
                        0.8 * median(thresholds));
    } else {
      thresholds.push_back(r.cameras[RELDISP_CAMERA_LEFT].threshold);
    }
  }
  g_assert_cmpint(copied_frames, ==, 30);
  g_assert_cmpint(regions, ==, 0);
}

void test_border_invalidates_pair() {
  const int width = 200, height = 150;
  Texture wall(4, 100, 40, 9), object(5, 170, 40, 6);
  const double disparity = 12.0;
  // The object spans [a, b) in the right view and [a + d, b + d) in the
  // left one, each clipped to the frame.
  struct Case {
    double a, b;
    bool leftmost, rightmost;
  } cases[] = {
      {-30, 70, false, true},    // touches the left border
      {110, 220, true, false},   // touches the right border
      {-30, 230, false, false},  // spans the frame
      {50, 130, true, true},     // clear of both
  };
  for (const Case &c : cases) {
    Analyzer a;
    Image left(width, height), right(width, height);
    auto clip = [&](double v) { return std::clamp<double>(v, 0, width); };
    for (int frame = 0; frame < 2; frame++) {
      const double top = 40 + 5 * frame;
      const Rect in_left{clip(c.a + disparity), top, clip(c.b + disparity),
                         top + 60};
      const Rect in_right{clip(c.a), top, clip(c.b), top + 60};
      synthetic::render(left, &wall, 0, in_left, &object, 0);
      synthetic::render(right, &wall, 0, in_right, &object, 0);
      const ReldispResult r = a.process(left, right, frame * kFrameNs);
      if (frame == 0) continue;
      g_assert_cmpuint(r.n_objects, ==, 1);
      const ReldispObject &o = r.objects[0];
      g_assert_cmpint(o.leftmost_valid, ==, c.leftmost);
      g_assert_cmpint(o.rightmost_valid, ==, c.rightmost);
      g_assert_cmpint(o.valid, ==, c.leftmost || c.rightmost);
      if (c.a < 0) g_assert_true(o.left.left_at_border);
      if (c.b + disparity > width) g_assert_true(o.left.right_at_border);
      if (o.valid) g_assert_cmpfloat_with_epsilon(o.disparity, disparity, 0.3);
    }
  }
}

// The vertical extents of the two views must agree: a vertical shift within
// the tolerance is reported, beyond it the pairs are refused.
void test_vertical_offset_and_mismatch() {
  const int width = 200, height = 150;
  Texture object(6, 170, 40, 6);
  for (double shift : {0.0, 4.5, -7.0, 20.0}) {
    Analyzer a;
    Image left(width, height), right(width, height);
    for (int frame = 0; frame < 2; frame++) {
      const double x = 60 + 6 * frame;
      synthetic::render(left, nullptr, 80, {x + 10, 30, x + 70, 100}, &object,
                        0);
      synthetic::render(right, nullptr, 80,
                        {x, 30 - shift, x + 60, 100 - shift}, &object, 0);
      const ReldispResult r = a.process(left, right, frame * kFrameNs);
      if (frame == 0) continue;
      const ReldispObject &o = r.objects[0];
      g_assert_cmpuint(r.n_objects, ==, 1);
      if (std::fabs(shift) <= 12.0) {
        g_assert_true(o.valid);
        g_assert_cmpfloat_with_epsilon(o.vertical_offset, shift, 0.25);
        g_assert_cmpfloat_with_epsilon(o.disparity, 10.0, 0.25);
      } else {
        g_assert_false(o.valid);
        g_assert_false(o.leftmost_valid || o.rightmost_valid);
      }
    }
  }
}

void test_distance_formulas() {
  const int width = 320, height = 120;
  ReldispParams p;
  reldisp_params_init_defaults(&p);
  p.baseline = 0.08;
  p.hfov = 60.0;
  p.disparity_offset = 1.5;
  Analyzer a(&p);
  Image left(width, height), right(width, height);
  for (int frame = 0; frame < 2; frame++) {
    const double x = 100 + 5 * frame;
    synthetic::render(left, nullptr, 60, {x + 20, 30, x + 80, 90}, nullptr,
                      200);
    synthetic::render(right, nullptr, 60, {x, 30, x + 60, 90}, nullptr, 200);
    const ReldispResult r = a.process(left, right, frame * kFrameNs);
    if (frame == 0) continue;
    const ReldispObject &o = r.objects[0];
    g_assert_true(o.valid);
    g_assert_true(o.has_distance);
    const double d = o.disparity + 1.5;
    g_assert_cmpfloat_with_epsilon(o.relative_distance, 160.0 / d, 1e-9);
    const double f = 160.0 / std::tan(30.0 * M_PI / 180.0);
    g_assert_cmpfloat_with_epsilon(o.distance, f * 0.08 / d, 1e-9);
    // relative distance = Z * tan(HFOV / 2) / B
    g_assert_cmpfloat_with_epsilon(
        o.relative_distance, o.distance * std::tan(M_PI / 6) / 0.08, 1e-9);
    g_assert_cmpfloat_with_epsilon(o.disparity, 20.0, 0.25);
  }

  // Without baseline or hfov there is no metric distance.
  p.hfov = 0.0;
  g_assert_cmpint(reldisp_analyzer_set_params(a.handle, &p), ==, RELDISP_OK);
  synthetic::render(left, nullptr, 60, {140, 30, 200, 90}, nullptr, 200);
  synthetic::render(right, nullptr, 60, {120, 30, 180, 90}, nullptr, 200);
  const ReldispResult r = a.process(left, right, 2 * kFrameNs);
  g_assert_true(r.objects[0].valid);
  g_assert_false(r.objects[0].has_distance);
}

// A camera with no new frame leaves both references where they were, so the
// next difference spans the same interval in both cameras.
void test_stale_camera() {
  const int width = 240, height = 120;
  Analyzer a;
  Image left(width, height), right(width, height);
  auto render_at = [&](int frame) {
    const double x = 60 + 9 * frame;
    synthetic::render(left, nullptr, 70, {x + 15, 20, x + 75, 100}, nullptr,
                      190);
    synthetic::render(right, nullptr, 70, {x, 20, x + 60, 100}, nullptr, 190);
  };
  render_at(0);
  a.process(left, right, 0);
  render_at(1);
  ReldispResult r;
  const ReldispPlane l = plane_of(left);
  g_assert_cmpint(reldisp_analyzer_process(a.handle, &l, nullptr, kFrameNs, &r),
                  ==, RELDISP_OK);
  g_assert_cmpint(r.state, ==, RELDISP_FRAME_STALE);
  g_assert_cmpuint(r.n_objects, ==, 0);
  render_at(2);
  r = a.process(left, right, 2 * kFrameNs);
  g_assert_cmpint(r.state, ==, RELDISP_FRAME_ANALYSED);
  // Both differences span frames 0..2: the same box in both cameras.
  const ReldispCameraMotion &lm = r.cameras[RELDISP_CAMERA_LEFT];
  const ReldispCameraMotion &rm = r.cameras[RELDISP_CAMERA_RIGHT];
  g_assert_cmpfloat_with_epsilon(lm.x0, 75.0, kEdgeTolerance);
  g_assert_cmpfloat_with_epsilon(lm.x1, 153.0, kEdgeTolerance);
  g_assert_cmpfloat_with_epsilon(lm.x0 - rm.x0, 15.0, kEdgeTolerance);
  g_assert_cmpfloat_with_epsilon(lm.x1 - rm.x1, 15.0, kEdgeTolerance);
  // A flat object moves only at its edges: the leading and the trailing
  // strip are two regions in each view, at the same depth and close, so one
  // object.
  g_assert_cmpuint(r.n_regions[RELDISP_CAMERA_LEFT], ==, 2);
  g_assert_cmpuint(r.n_objects, ==, 1);
  const ReldispObject &o = r.objects[0];
  g_assert_true(o.valid);
  g_assert_cmpfloat_with_epsilon(o.left.x0, 75.0, kEdgeTolerance);
  g_assert_cmpfloat_with_epsilon(o.left.x1, 153.0, kEdgeTolerance);
  g_assert_cmpfloat_with_epsilon(o.leftmost_disparity, 15.0, kEdgeTolerance);
  g_assert_cmpfloat_with_epsilon(o.rightmost_disparity, 15.0, kEdgeTolerance);
  for (int c = 0; c < 2; c++)
    for (uint32_t i = 0; i < r.n_regions[c]; i++)
      g_assert_cmpint(r.regions[c][i].object, ==, 0);
}

// Frames kept by the caller give exactly what copied frames give, through
// stale frames, errors, a time reset and switches between the two; the
// caller scribbles over every frame as soon as the promise lets it go, so a
// read of one the analyzer no longer owns changes the results.
void test_kept_frames_match_copied() {
  const int width = 200, height = 150, padding = 24;
  Analyzer copied, kept;
  g_assert_cmpint(reldisp_analyzer_set_frame_keeping(
                      kept.handle, RELDISP_FRAMES_KEPT_BY_CALLER),
                  ==, RELDISP_OK);
  g_assert_cmpint(reldisp_analyzer_get_frame_keeping(kept.handle), ==,
                  RELDISP_FRAMES_KEPT_BY_CALLER);
  g_assert_cmpint(reldisp_analyzer_set_frame_keeping(
                      kept.handle, static_cast<ReldispFrameKeeping>(7)),
                  ==, RELDISP_ERROR_INVALID_ARGUMENT);

  Texture wall(3, 110, 40, 10), body(4, 170, 50, 5);
  std::mt19937 rng(11);
  // The kept analyzer's frames: the last one given per camera is held.
  Image held[2];
  auto scribble = [](Image &image) {
    std::fill(image.pixels.begin(), image.pixels.end(), uint8_t{0x5a});
  };
  int analysed = 0, valid = 0;
  int64_t ts = 0;
  for (int frame = 0; frame < 44; frame++) {
    Image views[2] = {Image(width, height, padding),
                      Image(width, height, padding)};
    const double x = 30 + 3.5 * frame;
    synthetic::render(views[0], &wall, 0, {x + 12, 25, x + 80, 130}, &body, 0);
    synthetic::render(views[1], &wall, 0, {x, 25, x + 68, 130}, &body, 0);
    synthetic::add_noise(views[0], 1.5, rng);
    synthetic::add_noise(views[1], 1.5, rng);
    ts += frame == 25 ? 10 * 1000000000LL : kFrameNs;  // a gap: reset
    bool given[2] = {frame != 15, frame != 7 && frame != 16};
    ReldispPlane planes[2] = {plane_of(views[0]), plane_of(views[1])};
    if (frame == 30) planes[0].stride = width - 1;  // refused
    if (frame == 33)
      g_assert_cmpint(reldisp_analyzer_set_frame_keeping(kept.handle,
                                                         RELDISP_FRAMES_COPIED),
                      ==, RELDISP_OK);
    if (frame == 37)
      reldisp_analyzer_set_frame_keeping(kept.handle,
                                         RELDISP_FRAMES_KEPT_BY_CALLER);
    if (frame == 33) {
      // Copying again: nothing held needs to stay.
      scribble(held[0]);
      scribble(held[1]);
    }
    const ReldispPlane *in[2] = {given[0] ? &planes[0] : nullptr,
                                 given[1] ? &planes[1] : nullptr};
    ReldispResult a, b;
    const ReldispStatus sa =
        reldisp_analyzer_process(copied.handle, in[0], in[1], ts, &a);
    const ReldispStatus sb =
        reldisp_analyzer_process(kept.handle, in[0], in[1], ts, &b);
    g_assert_cmpint(sa, ==, sb);
    g_assert_cmpint(sa, ==,
                    frame == 30 ? RELDISP_ERROR_INVALID_FRAME : RELDISP_OK);
    for (int c = 0; c < 2; c++) {
      if (!given[c]) continue;
      scribble(held[c]);  // the frame before this one is let go
      held[c] = std::move(views[c]);
    }
    if (sa != RELDISP_OK) continue;
    g_assert_cmpint(a.state, ==, b.state);
    g_assert_cmpuint(a.n_objects, ==, b.n_objects);
    for (int c = 0; c < 2; c++) {
      const ReldispCameraMotion &ma = a.cameras[c], &mb = b.cameras[c];
      g_assert_cmpint(ma.motion, ==, mb.motion);
      g_assert_cmpfloat(ma.x0, ==, mb.x0);
      g_assert_cmpfloat(ma.x1, ==, mb.x1);
      g_assert_cmpfloat(ma.y0, ==, mb.y0);
      g_assert_cmpfloat(ma.y1, ==, mb.y1);
      g_assert_cmpuint(ma.moving_pixels, ==, mb.moving_pixels);
      g_assert_cmpfloat(ma.noise_sigma, ==, mb.noise_sigma);
      g_assert_cmpuint(a.n_regions[c], ==, b.n_regions[c]);
    }
    for (uint32_t i = 0; i < a.n_objects; i++) {
      g_assert_cmpint(a.objects[i].valid, ==, b.objects[i].valid);
      g_assert_cmpfloat(a.objects[i].disparity, ==, b.objects[i].disparity);
    }
    analysed += a.state == RELDISP_FRAME_ANALYSED;
    valid += a.n_objects > 0 && a.objects[0].valid;
  }
  // The comparisons above were of real measurements.
  g_assert_cmpint(analysed, >=, 30);
  g_assert_cmpint(valid, >=, 20);
}

void test_masks() {
  const int width = 101, height = 77, stride = 128;
  Analyzer a;
  Image before(width, height), after(width, height);
  synthetic::render(before, nullptr, 50, {0, 0, 0, 0}, nullptr, 0);
  synthetic::render(after, nullptr, 50, {20, 10, 60, 50}, nullptr, 200);
  std::vector<uint8_t> mask(stride * height, 7);
  ReldispResult r;
  const ReldispPlane b = plane_of(before), c = plane_of(after);
  reldisp_analyzer_process_with_masks(a.handle, &b, &b, 0, mask.data(), stride,
                                      nullptr, 0, &r);
  g_assert_cmpint(mask[0], ==, 0);
  g_assert_cmpint(
      reldisp_analyzer_process_with_masks(a.handle, &c, &c, kFrameNs,
                                          mask.data(), stride, nullptr, 0, &r),
      ==, RELDISP_OK);
  long set = 0;
  for (int y = 0; y < height; y++)
    for (int x = 0; x < width; x++) set += mask[y * stride + x] == 255;
  g_assert_cmpint(set, ==, r.cameras[0].moving_pixels);
  g_assert_cmpint(mask[30 * stride + 40], ==, 255);
  g_assert_cmpint(mask[5 * stride + 5], ==, 0);
  // Padding bytes beyond the width are not touched.
  g_assert_cmpint(mask[stride - 1], ==, 7);
}

// No global state: two analyzers interleaved give what each gives alone.
void test_independent_instances() {
  const int width = 160, height = 100;
  Texture object(9, 160, 50, 5);
  auto run = [&](Analyzer &a, int frame, double disparity) {
    Image left(width, height), right(width, height);
    const double x = 40 + 6 * frame;
    synthetic::render(left, nullptr, 90,
                      {x + disparity, 20, x + disparity + 50, 80}, &object, 0);
    synthetic::render(right, nullptr, 90, {x, 20, x + 50, 80}, &object, 0);
    return a.process(left, right, frame * kFrameNs);
  };
  Analyzer one, two, alone;
  for (int frame = 0; frame < 4; frame++) {
    const ReldispResult r1 = run(one, frame, 8.0);
    const ReldispResult r2 = run(two, frame, 20.0);
    const ReldispResult r3 = run(alone, frame, 8.0);
    g_assert_cmpint(std::memcmp(&r1, &r3, sizeof(r1)), ==, 0);
    if (frame > 0)
      g_assert_cmpfloat_with_epsilon(r2.objects[0].disparity, 20.0, 0.25);
  }
}

void test_no_motion_no_object() {
  Analyzer a;
  Image img(90, 70);
  synthetic::render(img, nullptr, 128, {0, 0, 0, 0}, nullptr, 0);
  a.process(img, img, 0);
  const ReldispResult r = a.process(img, img, kFrameNs);
  g_assert_cmpint(r.state, ==, RELDISP_FRAME_ANALYSED);
  g_assert_false(r.cameras[0].motion);
  g_assert_cmpuint(r.n_objects, ==, 0);
  g_assert_cmpfloat(r.cameras[0].threshold, >=, 1.0);
}

// Gaussian noise from a fast generator: the long static-scene run needs
// hundreds of millions of samples.
void add_fast_noise(Image &image, double sigma, uint64_t &state) {
  for (int y = 0; y < image.height; y++) {
    uint8_t *row = image.row(y);
    for (int x = 0; x < image.width; x += 2) {
      auto next = [&] {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        return ((state >> 11) + 0.5) * (1.0 / 9007199254740992.0);
      };
      const double r = std::sqrt(-2.0 * std::log(next())) * sigma;
      const double a = 2 * M_PI * next();
      const double n[2] = {r * std::cos(a), r * std::sin(a)};
      for (int k = 0; k < 2 && x + k < image.width; k++)
        row[x + k] = static_cast<uint8_t>(
            std::clamp(std::lround(row[x + k] + n[k]), 0L, 255L));
    }
  }
}

// A static scene with sensor noise up to sigma 4: at most one valid report
// in 10 000 stereo frames.
void test_static_noise_10000_frames() {
  const int width = 128, height = 96;
  Texture wall(13, 120, 50, 8);
  Image clean(width, height);
  synthetic::render(clean, &wall, 0, {0, 0, 0, 0}, nullptr, 0);
  uint64_t state = 0x1234567ULL;
  for (double sigma : {2.0, 4.0}) {
    Analyzer a;
    Image left(width, height), right(width, height);
    int valid = 0;
    for (int frame = 0; frame <= 10000; frame++) {
      left = clean;
      right = clean;
      add_fast_noise(left, sigma, state);
      add_fast_noise(right, sigma, state);
      const ReldispResult r = a.process(left, right, frame * kFrameNs);
      for (uint32_t i = 0; i < r.n_objects; i++) valid += r.objects[i].valid;
    }
    if (g_test_verbose())
      g_printerr("noise sigma %.0f: %d valid in 10000 frames\n", sigma, valid);
    g_assert_cmpint(valid, <=, 1);
  }
}

// Motion cut by the top or bottom border: the horizontal pairs stay valid
// (the object's left and right edges are in view), the cut edge is flagged
// and left out of the vertical offset.
void test_top_and_bottom_borders() {
  const int width = 200, height = 150;
  Texture object(5, 170, 40, 6);
  for (bool top : {true, false}) {
    Analyzer a;
    Image left(width, height), right(width, height);
    for (int frame = 0; frame < 2; frame++) {
      const double x = 60 + 5 * frame;
      const double y0 = top ? 0 : 70, y1 = top ? 80 : height;
      synthetic::render(left, nullptr, 90, {x + 12, y0, x + 72, y1}, &object,
                        0);
      synthetic::render(right, nullptr, 90, {x, y0, x + 60, y1}, &object, 0);
      const ReldispResult r = a.process(left, right, frame * kFrameNs);
      if (frame == 0) continue;
      const ReldispObject &o = r.objects[0];
      g_assert_cmpuint(r.n_objects, ==, 1);
      g_assert_cmpint(o.left.top_at_border, ==, top);
      g_assert_cmpint(o.left.bottom_at_border, ==, !top);
      g_assert_cmpint(o.right.top_at_border, ==, top);
      g_assert_true(o.leftmost_valid && o.rightmost_valid);
      g_assert_cmpfloat_with_epsilon(o.disparity, 12.0, 0.25);
      g_assert_cmpfloat_with_epsilon(o.vertical_offset, 0.0, 0.25);
    }
  }
}

// One noise pixel, or a speck smaller than min_pixels per column, does not
// move an extremity.
void test_min_pixels_rejects_specks() {
  const int width = 200, height = 120;
  ReldispParams p;
  reldisp_params_init_defaults(&p);
  Analyzer a(&p);
  Image before(width, height), after(width, height);
  synthetic::render(before, nullptr, 80, {0, 0, 0, 0}, nullptr, 0);
  synthetic::render(after, nullptr, 80, {70, 30, 130, 90}, nullptr, 200);
  after.row(60)[20] = 255;  // a lone hot pixel far left
  after.row(61)[21] = 255;
  a.process(before, before, 0);
  const ReldispResult r = a.process(after, after, kFrameNs);
  g_assert_cmpfloat_with_epsilon(r.cameras[0].x0, 70.0, kEdgeTolerance);
}

}  // namespace

int main(int argc, char **argv) {
  g_test_init(&argc, &argv, nullptr);
  g_test_add_func("/core/params", test_params_defaults_and_validation);
  g_test_add_func("/core/bad-input", test_bad_input);
  g_test_add_func("/core/size-change-resets", test_size_change_resets);
  g_test_add_func("/core/time-resets", test_time_resets);
  g_test_add_func("/core/edges-at-known-positions",
                  test_edges_at_known_positions);
  g_test_add_func("/core/against-reference", test_against_reference);
  g_test_add_func("/core/shifted-textures", test_shifted_textures);
  g_test_add_func("/core/static-noise", test_static_noise_gives_no_report);
  g_test_add_func("/core/copied-frame-keeps-threshold",
                  test_copied_frame_keeps_threshold);
  g_test_add_func("/core/border", test_border_invalidates_pair);
  g_test_add_func("/core/vertical-offset", test_vertical_offset_and_mismatch);
  g_test_add_func("/core/distance", test_distance_formulas);
  g_test_add_func("/core/stale-camera", test_stale_camera);
  g_test_add_func("/core/kept-frames", test_kept_frames_match_copied);
  g_test_add_func("/core/masks", test_masks);
  g_test_add_func("/core/independent-instances", test_independent_instances);
  g_test_add_func("/core/no-motion", test_no_motion_no_object);
  g_test_add_func("/core/min-pixels", test_min_pixels_rejects_specks);
  g_test_add_func("/core/static-noise-10000", test_static_noise_10000_frames);
  g_test_add_func("/core/top-bottom-borders", test_top_and_bottom_borders);
  return g_test_run();
}
