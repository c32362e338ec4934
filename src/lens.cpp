// SPDX-License-Identifier: LGPL-2.1-or-later

#include "lens.hpp"

#include <cmath>

namespace reldisp {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Newton's steps from the distorted radius; a webcam lens converges in 3.
constexpr int kMaxSteps = 20;
constexpr double kConverged = 1e-12;

}  // namespace

Lens lens_of(const ReldispParams &params, int width, int height) {
  Lens lens;
  lens.k1 = params.k1;
  lens.k2 = params.k2;
  if (params.hfov > 0.0)
    lens.focal = (width * 0.5) / std::tan(params.hfov * kPi / 360.0);
  lens.cx = width * 0.5;
  lens.cy = height * 0.5;
  return lens;
}

void distort_point(const Lens &lens, double &x, double &y) {
  if (!lens.distorts() || !(lens.focal > 0.0)) return;
  const double xn = (x - lens.cx) / lens.focal;
  const double yn = (y - lens.cy) / lens.focal;
  const double r2 = xn * xn + yn * yn;
  const double scale = 1.0 + lens.k1 * r2 + lens.k2 * r2 * r2;
  x = lens.cx + lens.focal * xn * scale;
  y = lens.cy + lens.focal * yn * scale;
}

bool undistort_point(const Lens &lens, double &x, double &y) {
  if (!lens.distorts() || !(lens.focal > 0.0)) return true;
  const double xd = (x - lens.cx) / lens.focal;
  const double yd = (y - lens.cy) / lens.focal;
  const double rd = std::hypot(xd, yd);
  if (rd == 0.0) return true;
  // Solve r (1 + k1 r^2 + k2 r^4) = rd for the ideal radius r.
  double r = rd;
  for (int step = 0; step < kMaxSteps; step++) {
    const double r2 = r * r;
    const double f = r * (1.0 + lens.k1 * r2 + lens.k2 * r2 * r2) - rd;
    const double slope = 1.0 + 3.0 * lens.k1 * r2 + 5.0 * lens.k2 * r2 * r2;
    // Past the fold of the model a larger ideal radius images nearer the
    // centre: no inverse.
    if (!(slope > 0.0)) return false;
    const double next = r - f / slope;
    if (!(next > 0.0) || !std::isfinite(next)) return false;
    const bool done = std::fabs(next - r) < kConverged;
    r = next;
    if (done) {
      const double scale = r / rd;
      x = lens.cx + lens.focal * xd * scale;
      y = lens.cy + lens.focal * yd * scale;
      return true;
    }
  }
  return false;
}

void undistort_box(const Lens &lens, double &x0, double &y0, double &x1,
                   double &y1) {
  if (!lens.distorts()) return;
  const double xm = 0.5 * (x0 + x1), ym = 0.5 * (y0 + y1);
  double ax = x0, ay = ym, bx = x1, by = ym;
  double cx = xm, cy = y0, dx = xm, dy = y1;
  if (undistort_point(lens, ax, ay)) x0 = ax;
  if (undistort_point(lens, bx, by)) x1 = bx;
  if (undistort_point(lens, cx, cy)) y0 = cy;
  if (undistort_point(lens, dx, dy)) y1 = dy;
}

}  // namespace reldisp
