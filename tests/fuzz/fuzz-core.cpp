// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Fuzz target for the core's C API: random sizes (1x1 to 4096x4096), strides,
// pixel garbage, missing frames, timestamps and parameters, the canvas with
// random shapes, the scene with random settings.  Built with ASan and UBSan
// it must never crash, read out of bounds or leak; every call that fails
// must say why.
//
// With libFuzzer (clang -fsanitize=fuzzer) the entry point is
// LLVMFuzzerTestOneInput; otherwise main() feeds it random inputs for a
// bounded time:  fuzz-core [--seconds N] [--seed N]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "reldisp-canvas.h"
#include "reldisp-core.h"
#include "reldisp-scene.h"

namespace {

// Stretches the input into as many pseudo-random values as needed.
class Stream {
 public:
  Stream(const uint8_t *data, size_t size) {
    state_ = 0x9e3779b97f4a7c15ULL;
    for (size_t i = 0; i < size; i++)
      state_ = (state_ ^ data[i]) * 0x100000001b3ULL;
    data_ = data;
    size_ = size;
  }
  uint64_t next() {
    if (pos_ < size_) state_ ^= data_[pos_++];
    state_ ^= state_ << 13;
    state_ ^= state_ >> 7;
    state_ ^= state_ << 17;
    return state_;
  }
  int range(int lo, int hi) {
    return lo + static_cast<int>(next() % static_cast<uint64_t>(hi - lo + 1));
  }
  double real(double lo, double hi) {
    return lo + (hi - lo) * ((next() >> 11) * (1.0 / 9007199254740992.0));
  }
  bool chance(int percent) { return range(0, 99) < percent; }

 private:
  uint64_t state_;
  const uint8_t *data_;
  size_t size_;
  size_t pos_ = 0;
};

int frame_side(Stream &s) {
  // Mostly small, sometimes large, rarely the largest.
  const int kind = s.range(0, 99);
  if (kind < 70) return s.range(1, 96);
  if (kind < 97) return s.range(97, 700);
  return s.range(701, 4096);
}

double wild(Stream &s, double lo, double hi) {
  switch (s.range(0, 9)) {
    case 0:
      return NAN;
    case 1:
      return s.chance(50) ? INFINITY : -INFINITY;
    case 2:
      return s.real(-1e6, 1e6);
    default:
      return s.real(lo, hi);
  }
}

void fill(Stream &s, std::vector<uint8_t> &buffer) {
  const uint8_t base = static_cast<uint8_t>(s.next());
  const int kind = s.range(0, 2);
  for (size_t i = 0; i < buffer.size(); i++) {
    if (kind == 0)
      buffer[i] = base;
    else if (kind == 1)
      buffer[i] = static_cast<uint8_t>(s.next());
    else
      buffer[i] = static_cast<uint8_t>(base + (i % 7) * 9);
  }
}

void check(bool ok, const char *what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz-core: %s\n", what);
    std::abort();
  }
}

void fuzz_analyzer(Stream &s) {
  ReldispParams p;
  reldisp_params_init_defaults(&p);
  if (s.chance(50)) {
    p.blur_sigma = wild(s, 0, 20);
    p.threshold = s.range(-5, 300);
    p.noise_factor = wild(s, 0.5, 100);
    p.min_pixels = s.range(-2, 20000);
    p.border_margin = s.range(-2, 20000);
    p.vertical_tolerance = wild(s, 0, 100);
    p.baseline = wild(s, 0, 2);
    p.hfov = wild(s, 0, 200);
    p.disparity_offset = wild(s, -100, 100);
    p.max_frame_gap_ns = s.chance(10) ? -1 : s.range(0, 1000000000);
    p.min_area = s.range(-2, 5000);
    p.merge_distance = s.range(-2, 300);
    p.max_objects = s.range(-1, 20);
    p.separate_objects = s.chance(20) ? 0 : 1;
    p.min_disparity = wild(s, -200, 50);
    p.max_disparity = wild(s, 0, 500);
    p.vertical_offset = wild(s, -50, 50);
    p.estimate_vertical_offset = s.chance(20) ? 0 : 1;
    p.distance_scale = wild(s, 0, 100);
    p.smoothing = wild(s, 0, 70);
    p.smoothing_beta = wild(s, 0, 120);
    p.min_confidence = wild(s, -0.2, 1.2);
    p.hold_time = wild(s, -1, 3);
  }
  const char *why = nullptr;
  ReldispAnalyzer *a = reldisp_analyzer_new(&p, &why);
  const bool params_ok = reldisp_params_validate(&p, nullptr) == RELDISP_OK;
  check((a != nullptr) == params_ok, "new() disagrees with validate()");
  if (!a) {
    check(why && *why, "a refused analyzer says nothing");
    return;
  }
  int width = frame_side(s), height = frame_side(s);
  // Keep the frame area bounded so that an iteration stays quick.
  while (static_cast<int64_t>(width) * height > 4096LL * 1024) height /= 2;
  height = std::max(height, 1);
  int64_t timestamp = s.range(-2, 1000) * 1000000LL;
  const int frames = s.range(1, 6);
  for (int f = 0; f < frames; f++) {
    if (s.chance(15)) {  // a size change, or a mismatched pair
      width = std::max(1, std::min(4096, width + s.range(-3, 3)));
      height = std::max(1, std::min(1024, height + s.range(-3, 3)));
    }
    const int padding = s.chance(50) ? s.range(0, 64) : 0;
    const int stride = width + padding - (s.chance(3) ? padding + 1 : 0);
    const int right_width =
        s.chance(5) ? std::max(1, width + s.range(-2, 2)) : width;
    std::vector<uint8_t> left(static_cast<size_t>(std::max(stride, width)) *
                              height),
        right(static_cast<size_t>(std::max(stride, right_width)) * height);
    fill(s, left);
    fill(s, right);
    ReldispPlane l{left.data(), width, height, stride};
    ReldispPlane r{right.data(), right_width, height,
                   std::max(stride, right_width)};
    if (s.chance(3)) l.data = nullptr;
    std::vector<uint8_t> mask;
    uint8_t *mask_ptr = nullptr;
    int mask_stride = 0;
    if (s.chance(30)) {
      mask_stride = width + s.range(-1, 8);
      mask.assign(static_cast<size_t>(std::max(mask_stride, width)) * height,
                  0);
      mask_ptr = mask.data();
    }
    ReldispResult result;
    timestamp += s.chance(10) ? -s.range(0, 100000000) : s.range(0, 100000000);
    const ReldispPlane *lp = s.chance(10) ? nullptr : &l;
    const ReldispPlane *rp = s.chance(10) ? nullptr : &r;
    const ReldispStatus status = reldisp_analyzer_process_with_masks(
        a, lp, rp, timestamp, mask_ptr, mask_stride, mask_ptr, mask_stride,
        &result);
    if (status != RELDISP_OK) {
      check(*reldisp_analyzer_last_error(a) != '\0', "an error says nothing");
      check(result.n_objects == 0, "an error left objects");
      continue;
    }
    check(result.n_objects <= RELDISP_MAX_OBJECTS, "too many objects");
    check(result.n_objects <= static_cast<uint32_t>(p.max_objects),
          "more objects than max_objects");
    for (uint32_t i = 0; i < result.n_objects; i++) {
      const ReldispObject &o = result.objects[i];
      if (o.valid) check(std::isfinite(o.disparity), "a valid NaN disparity");
      check(o.left.x0 >= 0 && o.left.x1 <= width, "a box outside the frame");
      check(o.id > 0, "an object without an id");
    }
    for (int c = 0; c < 2; c++) {
      check(result.n_regions[c] <= RELDISP_MAX_REGIONS, "too many regions");
      for (uint32_t i = 0; i < result.n_regions[c]; i++) {
        const int object = result.regions[c][i].object;
        check(object >= -1 && object < static_cast<int>(result.n_objects),
              "a region of no object");
      }
    }
    if (s.chance(10)) {
      ReldispCalibration cal;
      const double distance = wild(s, -1, 10);
      const ReldispStatus cs = reldisp_analyzer_calibrate(a, distance, &cal);
      if (cs != RELDISP_OK) {
        check(*reldisp_analyzer_last_error(a) != '\0',
              "a failed calibration says nothing");
      } else {
        ReldispParams now;
        reldisp_analyzer_get_params(a, &now);
        check(reldisp_params_validate(&now, nullptr) == RELDISP_OK,
              "calibration left invalid parameters");
      }
    }
    if (s.chance(10)) reldisp_analyzer_reset(a);
    if (s.chance(10)) {
      ReldispParams q = p;
      q.blur_sigma = wild(s, 0, 20);
      reldisp_analyzer_set_params(a, &q);
    }
  }
  reldisp_analyzer_free(a);
}

void fuzz_canvas(Stream &s) {
  const int width = s.range(1, 300), height = s.range(1, 200);
  ReldispCanvas c;
  std::memset(&c, 0, sizeof(c));
  c.width = width;
  c.height = height;
  c.n_planes = s.range(0, 5);
  std::vector<std::vector<uint8_t>> storage(4);
  for (int p = 0; p < std::min(c.n_planes, 4); p++) {
    ReldispCanvasPlane &pl = c.planes[p];
    pl.sample_size = s.range(0, 5);
    pl.shift_x = s.range(-1, 3);
    pl.shift_y = s.range(-1, 3);
    const int cols = width >> std::clamp(pl.shift_x, 0, 2);
    pl.stride =
        (cols + 1) * std::clamp(pl.sample_size, 1, 4) - (s.chance(5) ? 8 : 0);
    const int rows = (height >> std::clamp(pl.shift_y, 0, 2)) + 1;
    storage[p].assign(static_cast<size_t>(std::max(pl.stride, 1)) * rows + 16,
                      0);
    pl.data = s.chance(3) ? nullptr : storage[p].data();
    for (int i = 0; i < 4; i++)
      pl.channels[i] = static_cast<ReldispChannel>(s.range(0, 7));
  }
  const bool valid = reldisp_canvas_validate(&c, nullptr) == RELDISP_OK;
  for (int k = 0; k < 4; k++) {
    const double x0 = wild(s, -50, width + 50), y0 = wild(s, -50, height + 50);
    const double x1 = wild(s, -50, width + 50), y1 = wild(s, -50, height + 50);
    const uint32_t rgb = static_cast<uint32_t>(s.next());
    switch (s.range(0, 4)) {
      case 0:
        reldisp_canvas_line(&c, x0, y0, x1, y1, rgb, s.range(-1, 5));
        break;
      case 1:
        reldisp_canvas_rectangle(&c, x0, y0, x1, y1, rgb, s.range(-1, 5));
        break;
      case 2:
        reldisp_canvas_fill(&c, s.range(-50, width), s.range(-50, height),
                            s.range(-5, 400), s.range(-5, 300), rgb);
        break;
      case 3:
        reldisp_canvas_label(&c, s.range(-20, width), s.range(-20, height),
                             "d=12.3px Z=1.2m", s.real(-1, 3), rgb, 0);
        break;
      default: {
        std::vector<uint8_t> grey(static_cast<size_t>(width) * height, 200);
        reldisp_canvas_put_grey(&c, s.range(-10, width), s.range(-10, height),
                                grey.data(), width, width, height);
      }
    }
  }
  (void)valid;
}

void fuzz_scene(Stream &s) {
  ReldispSceneParams p;
  reldisp_scene_params_init_defaults(&p);
  p.scenario = static_cast<ReldispScenario>(s.range(-1, 4));
  p.baseline = wild(s, 0.01, 1);
  p.hfov = wild(s, 10, 170);
  p.convergence = wild(s, -30, 30);
  p.vertical_shift = wild(s, -50, 50);
  p.distance = wild(s, 0.3, 5.5);
  p.noise = wild(s, 0, 10);
  p.flicker = wild(s, 0, 1);
  const char *why = nullptr;
  ReldispScene *scene = reldisp_scene_new(&p, &why);
  if (!scene) {
    check(why && *why, "a refused scene says nothing");
    return;
  }
  const int width = s.range(1, 64), height = s.range(1, 48);
  std::vector<uint8_t> luma(static_cast<size_t>(width) * height);
  ReldispSceneTruth truth;
  const double t = wild(s, 0, 100);
  reldisp_scene_render(scene, static_cast<ReldispCamera>(s.range(0, 1)), t,
                       width, height, luma.data(), width, nullptr, 0);
  reldisp_scene_truth(scene, t, width, height, &truth);
  reldisp_scene_free(scene);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  Stream s(data, size);
  switch (s.range(0, 9)) {
    case 0:
      fuzz_canvas(s);
      break;
    case 1:
      fuzz_scene(s);
      break;
    default:
      fuzz_analyzer(s);
      break;
  }
  return 0;
}

#ifndef RELDISP_LIBFUZZER
int main(int argc, char **argv) {
  double seconds = 20;
  uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--seconds")) seconds = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--seed"))
      seed = std::strtoull(argv[i + 1], nullptr, 10);
  }
  const auto end =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  uint64_t iterations = 0;
  uint8_t input[64];
  uint64_t x = seed * 0x9e3779b97f4a7c15ULL + 1;
  while (std::chrono::steady_clock::now() < end) {
    for (uint8_t &b : input) {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      b = static_cast<uint8_t>(x);
    }
    LLVMFuzzerTestOneInput(input, sizeof(input));
    iterations++;
  }
  std::printf("fuzz-core: %llu inputs in %.0f s, no crash\n",
              static_cast<unsigned long long>(iterations), seconds);
  return iterations > 0 ? 0 : 1;
}
#endif
