// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Core benchmark: reldisp's motion pass per stereo pair against a naive
// composition of the paper's steps with OpenCV (absdiff, GaussianBlur 5x5,
// threshold, extent scan) and against copying the two frames (the floor).
// One thread, frames rendered before timing, the three methods interleaved
// in each repetition so that their ratios hold on a noisy machine.
//
// A fourth line times the core on the first pair repeated (nothing moving),
// the least it costs; a fifth with the frames copied into the core; a sixth
// on 16 frames of reldisptestsrc's crowd scenario (seven figures, a tape).
// --only-core times nothing else, for a profiler.
//
//   bench-core [--reps N] [--pairs N] [--only-core] [--size WxH]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "reldisp-core.h"
#include "reldisp-scene.h"
#include "synthetic-stereo.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Sequence {
  int width, height;
  std::vector<synthetic::Image> left, right;
};

Sequence render_sequence(int width, int height, int frames) {
  Sequence s{width, height, {}, {}};
  synthetic::Texture wall(1, 110, 50, 12), body(2, 160, 60, 6);
  std::mt19937 rng(7);
  for (int i = 0; i < frames; i++) {
    synthetic::Image l(width, height), r(width, height);
    const double x = width * 0.3 + width * 0.01 * i;
    const synthetic::Rect in_right{x, height * 0.2, x + width * 0.3,
                                   height * 0.85};
    const synthetic::Rect in_left{in_right.x0 + width * 0.03, in_right.y0,
                                  in_right.x1 + width * 0.03, in_right.y1};
    synthetic::render(l, &wall, 0, in_left, &body, 0);
    synthetic::render(r, &wall, 0, in_right, &body, 0);
    synthetic::add_noise(l, 2.0, rng);
    synthetic::add_noise(r, 2.0, rng);
    s.left.push_back(std::move(l));
    s.right.push_back(std::move(r));
  }
  return s;
}

// The crowd scenario (reldisptestsrc's): seven figures, a tape, shadows.
Sequence render_crowd(int width, int height, int frames) {
  Sequence s{width, height, {}, {}};
  ReldispSceneParams params;
  reldisp_scene_params_init_defaults(&params);
  params.scenario = RELDISP_SCENARIO_CROWD;
  ReldispScene *scene = reldisp_scene_new(&params, nullptr);
  if (!scene) {
    std::fprintf(stderr, "bench-core: the crowd scene failed\n");
    std::exit(1);
  }
  for (int i = 0; i < frames; i++) {
    synthetic::Image l(width, height), r(width, height);
    const double t = 4.0 + i / 30.0;
    reldisp_scene_render(scene, RELDISP_CAMERA_LEFT, t, width, height,
                         l.pixels.data(), l.stride, nullptr, 0);
    reldisp_scene_render(scene, RELDISP_CAMERA_RIGHT, t, width, height,
                         r.pixels.data(), r.stride, nullptr, 0);
    s.left.push_back(std::move(l));
    s.right.push_back(std::move(r));
  }
  reldisp_scene_free(scene);
  return s;
}

// The paper's steps as one would first write them with OpenCV.
struct Naive {
  cv::Mat diff, blurred, mask, column_max;
  double checksum = 0;

  void camera(const synthetic::Image &previous,
              const synthetic::Image &current) {
    const cv::Mat a(current.height, current.width, CV_8UC1,
                    const_cast<uint8_t *>(current.pixels.data()),
                    current.stride);
    const cv::Mat b(previous.height, previous.width, CV_8UC1,
                    const_cast<uint8_t *>(previous.pixels.data()),
                    previous.stride);
    cv::absdiff(a, b, diff);
    cv::GaussianBlur(diff, blurred, cv::Size(5, 5), 1.0);
    cv::threshold(blurred, mask, 12, 255, cv::THRESH_BINARY);
    cv::reduce(mask, column_max, 0, cv::REDUCE_MAX);
    int first = -1, last = -1;
    const uint8_t *c = column_max.ptr<uint8_t>(0);
    for (int x = 0; x < column_max.cols; x++)
      if (c[x]) {
        if (first < 0) first = x;
        last = x;
      }
    checksum += first + last;
  }
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Figures {
  std::string name;
  std::vector<double> per_pair_ms;
};

void run_size(int width, int height, int reps, int pairs, bool only_core) {
  const int frames = 16;
  const Sequence seq = render_sequence(width, height, frames);
  const Sequence crowd = render_crowd(width, height, frames);
  Naive naive;
  std::vector<uint8_t> copy_left(static_cast<size_t>(width) * height);
  std::vector<uint8_t> copy_right(copy_left.size());
  volatile uint8_t sink = 0;
  ReldispResult result;

  // One stereo pair into an analyzer that keeps its own clock.
  struct Timed {
    ReldispAnalyzer *analyzer;
    int64_t timestamp;
  };
  auto process = [&](Timed &t, const synthetic::Image &l,
                     const synthetic::Image &r) {
    const ReldispPlane pl{l.pixels.data(), width, height, l.stride};
    const ReldispPlane pr{r.pixels.data(), width, height, r.stride};
    reldisp_analyzer_process(t.analyzer, &pl, &pr, t.timestamp += 33333333,
                             &result);
  };
  // As the element runs it: the frames stay where the caller has them.
  Timed kept{reldisp_analyzer_new(nullptr, nullptr), 0};
  reldisp_analyzer_set_frame_keeping(kept.analyzer,
                                     RELDISP_FRAMES_KEPT_BY_CALLER);
  Timed copied{reldisp_analyzer_new(nullptr, nullptr), 0};
  Timed still_kept{reldisp_analyzer_new(nullptr, nullptr), 0};
  reldisp_analyzer_set_frame_keeping(still_kept.analyzer,
                                     RELDISP_FRAMES_KEPT_BY_CALLER);
  auto core = [&](int i) {
    process(kept, seq.left[i % frames], seq.right[i % frames]);
  };
  auto copying = [&](int i) {
    process(copied, seq.left[i % frames], seq.right[i % frames]);
  };
  auto still = [&](int) { process(still_kept, seq.left[0], seq.right[0]); };
  // The crowd loops back to its first frame: one jump in sixteen.
  Timed crowd_kept{reldisp_analyzer_new(nullptr, nullptr), 0};
  reldisp_analyzer_set_frame_keeping(crowd_kept.analyzer,
                                     RELDISP_FRAMES_KEPT_BY_CALLER);
  auto crowded = [&](int i) {
    process(crowd_kept, crowd.left[i % frames], crowd.right[i % frames]);
  };
  auto opencv = [&](int i) {
    naive.camera(seq.left[(i + frames - 1) % frames], seq.left[i % frames]);
    naive.camera(seq.right[(i + frames - 1) % frames], seq.right[i % frames]);
  };
  auto floor = [&](int i) {
    std::memcpy(copy_left.data(), seq.left[i % frames].pixels.data(),
                copy_left.size());
    std::memcpy(copy_right.data(), seq.right[i % frames].pixels.data(),
                copy_right.size());
    sink = sink + copy_left[i % copy_left.size()] + copy_right[0];
  };

  std::vector<Figures> figures = {{"reldisp core", {}},
                                  {"naive OpenCV composition", {}},
                                  {"memcpy of both frames (floor)", {}},
                                  {"reldisp core, nothing moving", {}},
                                  {"reldisp core, frames copied", {}},
                                  {"reldisp core, crowd scenario", {}}};
  const std::function<void(int)> methods[] = {core,  opencv,  floor,
                                              still, copying, crowded};
  const size_t n_methods = only_core ? 1 : 6;
  for (int i = 0; i < frames; i++) core(i);  // warm up, allocate
  for (int rep = 0; rep < reps; rep++) {
    for (size_t m = 0; m < n_methods; m++) {
      for (int i = 0; i < frames; i++) methods[m](i);
      const auto t0 = Clock::now();
      for (int i = 0; i < pairs; i++) methods[m](i);
      const double ms =
          std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      figures[m].per_pair_ms.push_back(ms / pairs);
    }
  }
  reldisp_analyzer_free(kept.analyzer);
  reldisp_analyzer_free(still_kept.analyzer);
  reldisp_analyzer_free(copied.analyzer);
  reldisp_analyzer_free(crowd_kept.analyzer);
  figures.resize(n_methods);

  std::printf("\n%dx%d GRAY8, %d repetitions of %d stereo pairs\n", width,
              height, reps, pairs);
  std::printf(
      "| method | median ms/pair | min | max |\n| --- | --- | --- | --- |\n");
  for (const Figures &f : figures) {
    const auto [lo, hi] =
        std::minmax_element(f.per_pair_ms.begin(), f.per_pair_ms.end());
    std::printf("| %s | %.4f | %.4f | %.4f |\n", f.name.c_str(),
                median(f.per_pair_ms), *lo, *hi);
  }
  if (only_core) return;
  const double c = median(figures[0].per_pair_ms);
  const double n = median(figures[1].per_pair_ms);
  const double m = median(figures[2].per_pair_ms);
  const double still_ms = median(figures[3].per_pair_ms);
  const double copying_ms = median(figures[4].per_pair_ms);
  const double crowd_ms = median(figures[5].per_pair_ms);
  std::printf(
      "naive / reldisp = %.2fx (target >= 10x); reldisp / memcpy = "
      "%.2fx (target <= 8x); nothing moving / memcpy = %.2fx; frames "
      "copied: naive / reldisp = %.2fx; crowd / memcpy = %.2fx\n",
      n / c, c / m, still_ms / m, n / copying_ms, crowd_ms / m);
  (void)naive.checksum;
}

}  // namespace

int main(int argc, char **argv) {
  int reps = 9, pairs = 100;
  bool only_core = false;
  int only_width = 0, only_height = 0;
  for (int i = 1; i < argc; i++) {
    if (!std::strcmp(argv[i], "--only-core")) {
      only_core = true;
    } else if (i + 1 < argc && !std::strcmp(argv[i], "--reps")) {
      reps = std::max(1, std::atoi(argv[++i]));
    } else if (i + 1 < argc && !std::strcmp(argv[i], "--pairs")) {
      pairs = std::max(1, std::atoi(argv[++i]));
    } else if (i + 1 < argc && !std::strcmp(argv[i], "--size")) {
      if (std::sscanf(argv[++i], "%dx%d", &only_width, &only_height) != 2 ||
          only_width < 64 || only_height < 64) {
        std::fprintf(stderr, "bench-core: --size takes WxH, at least 64x64\n");
        return 2;
      }
    }
  }
  cv::setNumThreads(1);
  std::printf("bench-core: one thread; OpenCV %s\n", CV_VERSION);
  if (only_width) {
    run_size(only_width, only_height, reps, pairs, only_core);
    return 0;
  }
  run_size(640, 480, reps, pairs, only_core);
  run_size(1920, 1080, reps, std::max(1, pairs / 4), only_core);
  return 0;
}
