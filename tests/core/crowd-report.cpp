// SPDX-License-Identifier: LGPL-2.1-or-later
//
// What the analyzer makes of the crowd scenario, printed: its extremity
// pairs against what the scene shows at their columns, and how often each
// figure wholly in view and unoccluded is measured (and, where it is not,
// why).  A measurement, not a
// test: the crowd's targets are not met yet (docs/limitations.md).
//
//   crowd-report [SCENARIO [NOISE [SECONDS [MIN_CONFIDENCE [VERTICAL_SHIFT
//                [ESTIMATE_VERTICAL_OFFSET]]]]]]
//
// plays another scenario (walk, rotate, stand, two, cross, sideways,
// still, crowd), at another noise sigma, for another time, with another
// min_confidence (0 shows what the default withholds), with the right
// view VERTICAL_SHIFT px lower (cameras at different heights) or with
// estimate_vertical_offset off (0); the defaults are the crowd at noise 1
// for 20 s, level, with the analyzer's defaults.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "pair-check.hpp"

namespace {

// In ReldispScenario's order.
constexpr const char *kScenarioNames[] = {
    "walk", "rotate", "stand", "two", "cross", "sideways", "still", "crowd"};

bool scenario_named(const char *name, ReldispScenario &out) {
  for (size_t i = 0; i < sizeof kScenarioNames / sizeof kScenarioNames[0]; i++)
    if (std::strcmp(name, kScenarioNames[i]) == 0) {
      out = static_cast<ReldispScenario>(i);
      return true;
    }
  return false;
}

}  // namespace

int main(int argc, char **argv) {
  ReldispScenario scenario = RELDISP_SCENARIO_CROWD;
  double noise = pair_check::kPlayedNoise, seconds = 20.0;
  ReldispParams params;
  reldisp_params_init_defaults(&params);
  double vertical_shift = 0.0;
  const char *why = nullptr;
  if (argc > 4) params.min_confidence = std::atof(argv[4]);
  if (argc > 5) vertical_shift = std::atof(argv[5]);
  if (argc > 6) params.estimate_vertical_offset = std::atoi(argv[6]);
  if (argc > 7 || (argc > 1 && !scenario_named(argv[1], scenario)) ||
      (argc > 2 && !((noise = std::atof(argv[2])) >= 0.0)) ||
      (argc > 3 && !((seconds = std::atof(argv[3])) > 0.0)) ||
      !(std::fabs(vertical_shift) <= 100.0) ||
      reldisp_params_validate(&params, &why) != RELDISP_OK) {
    if (why) std::fprintf(stderr, "%s\n", why);
    std::fprintf(stderr,
                 "usage: %s [SCENARIO [NOISE [SECONDS [MIN_CONFIDENCE "
                 "[VERTICAL_SHIFT [ESTIMATE_VERTICAL_OFFSET]]]]]]\n",
                 argv[0]);
    return 2;
  }
  const pair_check::Tally t =
      pair_check::play(scenario, seconds, noise, &params, vertical_shift);
  std::printf(
      "%s, %.0f s at 640x480, noise %.1f, right view %.1f px lower: %d "
      "frames, %.2f valid objects a frame\n"
      "pairs %d: %d off > 1 px (%.2f %%), %d off > 5 px\n"
      "objects %d: %d off > 1 px, %d off > 5 px\n"
      "held objects %d: %d off > 1 px, %d off > 5 px, %d over another\n",
      kScenarioNames[scenario], seconds, noise, vertical_shift, t.frames,
      t.objects_per_frame(), t.pairs, t.off_1px,
      t.pairs ? 100.0 * t.off_1px / t.pairs : 0.0, t.off_5px, t.valid_objects,
      t.objects_off_1px, t.objects_off_5px, t.held_objects, t.held_off_1px,
      t.held_off_5px, t.held_overlaps);
  std::printf("valid objects by confidence (min-confidence %.2f):\n",
              params.min_confidence);
  for (int bin = 0; bin < pair_check::Tally::kConfidenceBins; bin++) {
    char range[32];
    if (bin == 0)
      std::snprintf(range, sizeof range, "below %.1f",
                    pair_check::Tally::kConfidenceBounds[0]);
    else if (bin == pair_check::Tally::kConfidenceBins - 1)
      std::snprintf(range, sizeof range, "%.1f and above",
                    pair_check::Tally::kConfidenceBounds[bin - 1]);
    else
      std::snprintf(range, sizeof range, "%.1f to %.1f",
                    pair_check::Tally::kConfidenceBounds[bin - 1],
                    pair_check::Tally::kConfidenceBounds[bin]);
    std::printf("  %s: %d, a pair off > 1 px in %d, > 5 px in %d\n", range,
                t.by_confidence[bin], t.by_confidence_off_1px[bin],
                t.by_confidence_off_5px[bin]);
  }
  for (int k = 0; k < RELDISP_SCENE_MAX_FIGURES; k++) {
    if (!t.visible[k]) continue;
    const int *why = t.unmeasured[k];
    std::printf(
        "figure %d: measured in %d of the %d frames it is in view; of the "
        "others, its own object invalid in %d, at another depth in %d, "
        "within a wider object in %d, partly in objects in %d, in none in "
        "%d\n",
        k + 1, t.measured[k], t.visible[k], why[pair_check::Tally::kOwnInvalid],
        why[pair_check::Tally::kOwnOtherDepth],
        why[pair_check::Tally::kWithinWider], why[pair_check::Tally::kPartly],
        why[pair_check::Tally::kInNone]);
    if (t.held[k])
      std::printf("  held at its depth in %d of the %d others\n", t.held[k],
                  t.visible[k] - t.measured[k]);
    if (t.still[k])
      std::printf(
          "  its extremities still (< %.0f px since the reference) in %d of "
          "the %d frames, measured in %d of them and in %d of the %d others\n",
          pair_check::kStillPixels, t.still[k], t.visible[k],
          t.measured_still[k], t.measured[k] - t.measured_still[k],
          t.visible[k] - t.still[k]);
  }
  return 0;
}
