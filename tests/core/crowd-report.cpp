// SPDX-License-Identifier: LGPL-2.1-or-later
//
// What the analyzer makes of the crowd scenario, printed: its extremity
// pairs against what the scene shows at their columns, and how often each
// figure wholly in view and unoccluded is measured.  A measurement, not a
// test: the crowd's targets are not met yet (docs/limitations.md).

#include <cstdio>

#include "pair-check.hpp"

int main() {
  const pair_check::Tally t = pair_check::play(RELDISP_SCENARIO_CROWD, 20.0);
  std::printf(
      "crowd, 20 s at 640x480: %d frames, %.2f valid objects a frame\n"
      "pairs %d: %d off > 1 px (%.2f %%), %d off > 5 px\n"
      "objects %d: %d off > 1 px, %d off > 5 px\n",
      t.frames, t.objects_per_frame(), t.pairs, t.off_1px,
      t.pairs ? 100.0 * t.off_1px / t.pairs : 0.0, t.off_5px, t.valid_objects,
      t.objects_off_1px, t.objects_off_5px);
  for (int k = 0; k < RELDISP_SCENE_MAX_FIGURES; k++)
    if (t.visible[k])
      std::printf("figure %d: measured in %d of the %d frames it is in view\n",
                  k + 1, t.measured[k], t.visible[k]);
  return 0;
}
