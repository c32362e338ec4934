// SPDX-License-Identifier: LGPL-2.1-or-later
//
// One frame's objects from the two cameras' regions (the analyzer's
// conjugate pairs), apart from the analyzer's frame handling.

#pragma once

#include <cstdint>
#include <vector>

#include "depth-check.hpp"
#include "object-tracker.hpp"
#include "patch-agreement.hpp"
#include "reldisp-core.h"

namespace reldisp {

// What finding objects reads and keeps from frame to frame: the
// analyzer's, borrowed.
struct ObjectFinding {
  const ReldispParams &params;
  const std::vector<ReldispRegion> (&regions)[2];
  DepthCheck &depth_check;
  ObjectTracker &tracker;
};

// Pairs the cameras' regions into result's objects, follows them, and
// orders them nearest valid first.  result holds the frame's cameras'
// motion; views are the pictures (null where a lens model makes the boxes
// other than picture coordinates), times the cameras' exposures.
void find_objects(ObjectFinding &f, int width, int64_t timestamp,
                  const ExposureTimes &times, const StereoViews *views,
                  ReldispResult *result);

}  // namespace reldisp
