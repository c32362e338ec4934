// SPDX-License-Identifier: LGPL-2.1-or-later
//
// From the two cameras' moving regions to objects: conjugate regions matched
// under the constraints of parallel cameras, and each object's extremity
// pairs checked and measured (object-tracker.hpp follows them from frame
// to frame).

#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "patch-agreement.hpp"
#include "reldisp-core.h"

namespace reldisp {

// Two disparities too far apart for one mover: further apart than an
// object's two pairs may be (kPairsSamePixels, kPairsAgreeFraction of the
// larger).
bool too_far_apart(double a, double b);

// Whether an object, in either view, is no taller than a thin band may be
// (a tape, kBandThickness blocks).
bool thin_mover(const ReldispObject &o);
// Whether it is also at least twice as long, in both views: a piece of a
// band, along which the motion ends where it fades, not at an edge, and
// whose stripes fit a period away.
bool band_piece(const ReldispObject &o);

// The region a camera's box of an object covers (its other fields zero).
ReldispRegion box_region(const ReldispCameraMotion &box);

// The rows offset (left minus right) that two boxes of one mover show, from
// their tops' and bottoms' offsets where each is clear of the borders
// (expected where neither is).  Where the two differ by more than the
// thresholding's pixel or two, the one nearer expected (the cameras'
// offset, as configured or estimated).
double boxes_vertical_offset(double tops, bool tops_clear, double bottoms,
                             bool bottoms_clear, double expected);

// max_disparity, or half the width where it is 0.
double largest_disparity(const ReldispParams &params, int width);

// An object's disparity from its valid extremity pairs (their mean; valid
// when there is one), and the distances of it.
void measure_pairs(const ReldispParams &params, int width, ReldispObject &o);
// Neither of o's pairs stands: o is measured again, not valid.
void refuse_pairs(const ReldispParams &params, int width, ReldispObject &o);

// Checks o's valid extremity pairs against each other and, with views
// (may be null: nothing refused or refined), against the pictures at each
// extremity; refuses a pair the pictures refute where the pairs disagree,
// places each pair they confirm between the pixels, measures the pairs
// again, and returns how well the pairs are borne out, 0..1.
// pictures_refute, when not null, receives for the left-most and the
// right-most pair whether the pictures, with texture to tell, do not
// confirm it (false where they were not compared).
double confirm_extremity_pairs(const ReldispParams &params, int width,
                               const StereoViews *views, ReldispObject &o,
                               bool (*pictures_refute)[2] = nullptr);

// o's confidence once its pairs are final: evidence (match quality times
// what confirm_extremity_pairs returned) for the valid pairs it has.
double confidence_of(const ReldispObject &o, double evidence);

// Neighbouring regions of each camera that are the same object, and their
// unions.
struct RegionMatch {
  int left_first, left_count;
  int right_first, right_count;
  ReldispRegion left, right;
  double quality;  // 0..1: rows, widths and pictures agree
  // The side (0: the left-most, 1: the right-most) whose extremity pair
  // alone the pictures bear out, where the regions' widths differ by more
  // than one mover's would; -1 for a match on both.
  int edge_only = -1;
};

// The objects among the regions (each camera's sorted left to right), in the
// same left-to-right order in both views.  With views (may be null), a pair
// whose pictures disagree where it says they show the same thing is
// refused, and better agreement ranks a pair higher.
// skew: how far apart in time (s) the two views' frames were exposed, at
// most; a mover's sides move at their own speeds, so its width then
// differs between the views.
std::vector<RegionMatch> match_regions(const ReldispParams &params, int width,
                                       const ReldispRegion *left, int n_left,
                                       const ReldispRegion *right, int n_right,
                                       const StereoViews *views, double skew);

}  // namespace reldisp
