// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Whether two regions, one per camera, show the same thing: the two
// pictures compared where the pair says they do, as evidence for region
// matching beyond boxes that happen to agree.

#pragma once

#include <cmath>

#include "frame-pair.hpp"
#include "reldisp-core.h"

namespace reldisp {

// The two cameras' current pictures (both the same size), and each
// camera's last differenced frames.
struct StereoViews {
  ReldispPlane left, right;
  FramePair motion[2];
  // The left camera's mean difference (grey levels) over a row of an
  // extremity's band above which the mover is taken to reach the
  // extremity on that row; 0 takes every row of the box.
  double moving_level = 0.0;
  // Each camera's bands in those frames: their rows are not a mover's
  // edge.
  BandBlocks bands[2] = {};
};

struct Agreement {
  // The normalised cross-correlation (-1..1), NaN when the left box has
  // too little texture (or too few pixels) to tell.
  double correlation;
  int shift;  // px from the pair's disparity where it is best
  // Where between the shifts either side of it the best lies (px from the
  // pair's rounded disparity, a parabola through the three); shift when
  // it is at the end of the search.
  double peak = 0.0;
};

// The left picture inside the left region's box against the right picture
// at the pair's disparity (left x - disparity, left y - vertical_offset),
// the best within kAgreementSearch px of that disparity: a moving object's
// extremities come partly from the reference frames, and free-running
// cameras expose the two pictures apart.
constexpr int kAgreementSearch = 8;
Agreement patch_agreement(const StereoViews &views, const ReldispRegion &left,
                          double disparity, double vertical_offset);

// Whether an extremity pair is one edge of one mover seen twice: the two
// cameras' pictures in a band at the extremity (side 0: the left-most, the
// band reaching inwards to the right; 1: the right-most), both current
// frames and both references tried (StereoViews::motion), compared at the
// pair's own disparity, the best within search px (kExtremitySearch, or
// up to kWidestExtremitySearch to see where pictures best at its end fit).
// Rows y0..y1 are the left camera's; of them, those on which the left
// camera's band moves (StereoViews::moving_level) and neither camera's
// bands (StereoViews::bands) lie within the band are compared.
constexpr int kExtremitySearch = 3;
constexpr int kWidestExtremitySearch = 6;
// The band's width, px (into the mover and out of it): a mover narrower
// than it has no edge of its own in the band, only its whole shape.
constexpr int kExtremityBand = 16;
Agreement extremity_agreement(const StereoViews &views, int side, double left_x,
                              double right_x, double y0, double y1,
                              double vertical_offset,
                              int search = kExtremitySearch);

// Where two regions' motion has one shape: each camera's signed
// difference of its current and reference frames (StereoViews::motion) in
// the left region's box, kShapeMargin px wider all round, against the
// right camera's at the disparity (left x - disparity, left y -
// vertical_offset), the best within kShapeSearch px of it, in half px, and
// kShapeSearchRows rows; shift is kShapeSearch (or its negative) where
// the best is at the search's end.  A mover narrower than the extremity
// band has no edge of its own to compare, only its shape, which both views
// see at its disparity whatever lies behind it.
constexpr int kShapeSearch = 3;
constexpr int kShapeSearchRows = 2;
constexpr int kShapeMargin = 4;
Agreement shape_agreement(const StereoViews &views, const ReldispRegion &left,
                          double disparity, double vertical_offset);

}  // namespace reldisp
