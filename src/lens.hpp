// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Radial lens distortion (Brown-Conrady, k1 and k2 in coordinates
// normalised by the focal length, about the picture's centre), taken out of
// the extremity coordinates only: the picture is left as the camera gave it.

#pragma once

#include "reldisp-core.h"

namespace reldisp {

struct Lens {
  double k1 = 0.0, k2 = 0.0;
  double focal = 0.0;  // px
  double cx = 0.0, cy = 0.0;
  bool distorts() const { return k1 != 0.0 || k2 != 0.0; }
};

// The lens of params (k1, k2, and the focal length from hfov) for a
// picture of width x height.
Lens lens_of(const ReldispParams &params, int width, int height);

// Where the lens shows the point the ideal pinhole camera images at (x, y)
// (px).
void distort_point(const Lens &lens, double &x, double &y);

// Where the ideal pinhole camera would have imaged the point the lens shows
// at (x, y) (px).  False, leaving the point, where the distortion model does
// not invert (a strong lens far outside its calibrated field).
bool undistort_point(const Lens &lens, double &x, double &y);

// A box's extremities in ideal coordinates: each vertical edge taken at the
// box's middle row, each horizontal one at its middle column.  Where a
// stereo pair's two points share a row, the residue of that choice is
// nearly the same in both views and cancels in their disparity.
void undistort_box(const Lens &lens, double &x0, double &y0, double &x1,
                   double &y1);

}  // namespace reldisp
