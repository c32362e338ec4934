// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The core on its own: a synthetic person walks back and forth between 0.7 m
// and 1.7 m in front of two parallel cameras 8 cm apart (the paper's first
// experiment); the core measures the disparity from motion alone and the
// demo compares it with the truth.
//
//   reldisp-core-demo [--frames N] [--csv FILE]

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "reldisp-core.h"
#include "synthetic-stereo.hpp"

namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr double kBaseline = 0.08;
constexpr double kHfovDegrees = 60.0;
constexpr double kFps = 30.0;
constexpr double kPi = 3.14159265358979323846;

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Distance of the walker at time t: constant speed, turning at the ends.
double walker_depth(double t) {
  const double period = 8.0;
  const double phase = std::fmod(t, period) / period;
  const double tri = phase < 0.5 ? phase * 2 : 2 - phase * 2;
  return 0.7 + 1.0 * tri;
}

}  // namespace

int main(int argc, char **argv) {
  int frames = 300;
  const char *csv_path = nullptr;
  for (int i = 1; i < argc; i++) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) {
      frames = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--csv") && i + 1 < argc) {
      csv_path = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--frames N] [--csv FILE]\n", argv[0]);
      return 2;
    }
  }
  if (frames < 2) {
    std::fprintf(stderr, "--frames must be at least 2\n");
    return 2;
  }

  ReldispParams params;
  reldisp_params_init_defaults(&params);
  params.baseline = kBaseline;
  params.hfov = kHfovDegrees;
  const char *why = nullptr;
  ReldispAnalyzer *analyzer = reldisp_analyzer_new(&params, &why);
  if (!analyzer) {
    std::fprintf(stderr, "cannot create the analyzer: %s\n", why);
    return 1;
  }

  FILE *csv = nullptr;
  if (csv_path) {
    csv = std::fopen(csv_path, "w");
    if (!csv) {
      std::perror(csv_path);
      reldisp_analyzer_free(analyzer);
      return 1;
    }
    std::fprintf(csv,
                 "frame,time_s,valid,disparity_px,distance_m,true_disparity_px,"
                 "true_distance_m\n");
  }

  const double focal = (kWidth / 2.0) / std::tan(kHfovDegrees * kPi / 360.0);
  synthetic::Texture wall(1, 110, 50, 12), body(2, 160, 60, 6);
  synthetic::Image left(kWidth, kHeight), right(kWidth, kHeight);
  std::mt19937 rng(42);
  std::vector<double> disparity_errors, distance_errors;
  int valid = 0;

  for (int frame = 0; frame < frames; frame++) {
    const double t = frame / kFps;
    const double depth = walker_depth(t);
    const double truth = focal * kBaseline / depth;
    // A body about 0.3 m wide whose arms wave: its width changes every frame,
    // so there is motion even when it turns round.
    const double half_width =
        focal * (0.12 + 0.04 * (1 + std::sin(t * 2 * kPi * 1.5))) / depth;
    const double height = std::min(focal * 1.2 / depth, kHeight * 0.8);
    const double top = (kHeight - height) / 2;
    const double centre = kWidth / 2.0;
    const synthetic::Rect in_left{centre - half_width + truth / 2, top,
                                  centre + half_width + truth / 2,
                                  top + height};
    const synthetic::Rect in_right{in_left.x0 - truth, top, in_left.x1 - truth,
                                   top + height};
    synthetic::render(left, &wall, 0, in_left, &body, 0);
    synthetic::render(right, &wall, 0, in_right, &body, 0);
    synthetic::add_noise(left, 2.0, rng);
    synthetic::add_noise(right, 2.0, rng);

    const ReldispPlane l{left.pixels.data(), kWidth, kHeight, left.stride};
    const ReldispPlane r{right.pixels.data(), kWidth, kHeight, right.stride};
    ReldispResult result;
    if (reldisp_analyzer_process(analyzer, &l, &r,
                                 static_cast<int64_t>(t * 1e9),
                                 &result) != RELDISP_OK) {
      std::fprintf(stderr, "frame %d: %s\n", frame,
                   reldisp_analyzer_last_error(analyzer));
      reldisp_analyzer_free(analyzer);
      return 1;
    }
    const bool ok = result.n_objects > 0 && result.objects[0].valid;
    const ReldispObject &o = result.objects[0];
    if (ok) {
      valid++;
      disparity_errors.push_back(std::fabs(o.disparity - truth));
      distance_errors.push_back(std::fabs(o.distance - depth) / depth);
    }
    if (csv)
      std::fprintf(csv, "%d,%.4f,%d,%.4f,%.4f,%.4f,%.4f\n", frame, t, ok,
                   ok ? o.disparity : NAN, ok ? o.distance : NAN, truth, depth);
  }
  if (csv) std::fclose(csv);
  reldisp_analyzer_free(analyzer);

  std::printf(
      "reldisp core demo: %d frames %dx%d, %d valid; median |disparity error| "
      "%.3f px; median distance error %.2f %%\n",
      frames, kWidth, kHeight, valid, median(disparity_errors),
      100.0 * median(distance_errors));
  return valid > 0 ? 0 : 1;
}
