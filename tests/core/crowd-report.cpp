// SPDX-License-Identifier: LGPL-2.1-or-later
//
// What the analyzer makes of the crowd scenario, printed: its extremity
// pairs against what the scene shows at their columns, and how often each
// figure wholly in view and unoccluded is measured.  A measurement, not a
// test: the crowd's targets are not met yet (docs/limitations.md).
//
//   crowd-report [SCENARIO [NOISE [SECONDS]]]
//
// plays another scenario (walk, rotate, stand, two, cross, sideways,
// still, crowd), at another noise sigma or for another time; the defaults
// are the crowd at noise 1 for 20 s.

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
  if (argc > 4 || (argc > 1 && !scenario_named(argv[1], scenario)) ||
      (argc > 2 && !((noise = std::atof(argv[2])) >= 0.0)) ||
      (argc > 3 && !((seconds = std::atof(argv[3])) > 0.0))) {
    std::fprintf(stderr, "usage: %s [SCENARIO [NOISE [SECONDS]]]\n", argv[0]);
    return 2;
  }
  const pair_check::Tally t = pair_check::play(scenario, seconds, noise);
  std::printf(
      "%s, %.0f s at 640x480, noise %.1f: %d frames, %.2f valid objects a "
      "frame\n"
      "pairs %d: %d off > 1 px (%.2f %%), %d off > 5 px\n"
      "objects %d: %d off > 1 px, %d off > 5 px\n",
      kScenarioNames[scenario], seconds, noise, t.frames, t.objects_per_frame(),
      t.pairs, t.off_1px, t.pairs ? 100.0 * t.off_1px / t.pairs : 0.0,
      t.off_5px, t.valid_objects, t.objects_off_1px, t.objects_off_5px);
  for (int k = 0; k < RELDISP_SCENE_MAX_FIGURES; k++)
    if (t.visible[k])
      std::printf("figure %d: measured in %d of the %d frames it is in view\n",
                  k + 1, t.measured[k], t.visible[k]);
  return 0;
}
