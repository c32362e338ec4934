// SPDX-License-Identifier: LGPL-2.1-or-later

#include "patch-agreement.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <vector>

namespace reldisp {

namespace {

// Samples across and down the box: enough for a stable correlation, few
// enough to compare every candidate pair of a frame.
constexpr int kGrid = 16;

constexpr int kSearch = kAgreementSearch;
// Rows either side of the pair's vertical offset searched: the boxes' top
// and bottom are as uncertain as their sides.
constexpr int kSearchRows = 2;

// Fewer samples than this say nothing.
constexpr int kMinimumSamples = 24;

// Below this standard deviation (grey levels) of the sampled left picture
// the box is too flat for a correlation to mean anything.
constexpr double kMinimumTexture = 4.0;

// The band compared at an extremity: px into the mover and out of it, and
// the least of it that says anything.
constexpr int kExtremityInside = 12;
constexpr int kExtremityOutside = 4;
static_assert(kExtremityInside + kExtremityOutside == kExtremityBand,
              "the band's width is the header's");
constexpr int kExtremityMinimumColumns = 8;
constexpr int kExtremityMinimumRows = 4;
static_assert(int64_t{kGrid} * kExtremityBand * 255 * 255 <= INT32_MAX,
              "an extremity band's sums of gradient products fit 32 bits");

// What is compared: the horizontal gradient (a central difference), not the
// level, so that smooth shading (a wall's slow gradients) does not
// correlate at any shift.
inline int detail(const uint8_t *row, int x) { return row[x + 1] - row[x - 1]; }

// The normalised cross-correlation of n samples from the sums of b, b^2
// and a b, with a's mean and variance: -1 where b is flat.
double correlation_of(int64_t sb, int64_t sbb, int64_t sab, double n,
                      double mean_a, double var_a) {
  const double mean_b = sb / n;
  const double var_b = sbb / n - mean_b * mean_b;
  if (var_b <= 0.0) return -1.0;
  return (sab / n - mean_a * mean_b) / std::sqrt(var_a * var_b);
}

// Where a parabola through (-1, before), (0, at), (1, after) peaks, at
// least as high as either neighbour: in [-0.5, 0.5].
double parabola_peak(double before, double at, double after) {
  const double curvature = before - 2.0 * at + after;
  if (!(curvature < 0.0)) return 0.0;
  return std::clamp(0.5 * (before - after) / curvature, -0.5, 0.5);
}

}  // namespace

Agreement patch_agreement(const StereoViews &views, const ReldispRegion &left,
                          double disparity, double vertical_offset) {
  const ReldispPlane &a = views.left, &b = views.right;
  const int shift_x = static_cast<int>(std::lround(disparity));
  const int shift_y = static_cast<int>(std::lround(vertical_offset));
  // The part of the box whose partner lies inside the right picture at
  // every searched shift.
  const int x0 = std::max(
      {static_cast<int>(std::ceil(left.x0)), 1, shift_x + kSearch + 1});
  const int x1 = std::min({static_cast<int>(std::floor(left.x1)), a.width - 1,
                           b.width + shift_x - kSearch - 1});
  const int y0 = std::max(
      {static_cast<int>(std::ceil(left.y0)), 0, shift_y + kSearchRows});
  const int y1 = std::min({static_cast<int>(std::floor(left.y1)), a.height,
                           b.height + shift_y - kSearchRows});
  const Agreement none{std::numeric_limits<double>::quiet_NaN(), 0};
  const int nx = std::min(kGrid, x1 - x0), ny = std::min(kGrid, y1 - y0);
  if (nx < 1 || ny < 1 || nx * ny < kMinimumSamples) return none;

  int xs[kGrid], ys[kGrid];
  for (int k = 0; k < nx; k++)
    xs[k] = x0 + static_cast<int>((k + 0.5) * (x1 - x0) / nx);
  for (int k = 0; k < ny; k++)
    ys[k] = y0 + static_cast<int>((k + 0.5) * (y1 - y0) / ny);
  // The left samples, read once; integer gradients, so the sums are exact.
  int va[kGrid * kGrid];
  int64_t sa = 0, saa = 0;
  for (int j = 0; j < ny; j++) {
    const uint8_t *row = a.data + static_cast<ptrdiff_t>(ys[j]) * a.stride;
    for (int i = 0; i < nx; i++) {
      const int v = detail(row, xs[i]);
      va[j * nx + i] = v;
      sa += v;
      saa += v * v;
    }
  }
  const double n = nx * ny;
  const double mean_a = sa / n;
  const double var_a = saa / n - mean_a * mean_a;
  if (var_a < kMinimumTexture * kMinimumTexture) return none;

  // The correlation with the right picture moved by (s, t) px.
  auto correlation_at = [&](int s, int t) {
    int64_t sb = 0, sbb = 0, sab = 0;
    for (int j = 0; j < ny; j++) {
      const uint8_t *rb =
          b.data + static_cast<ptrdiff_t>(ys[j] - shift_y + t) * b.stride;
      const int *row_a = va + j * nx;
      for (int i = 0; i < nx; i++) {
        const int vb = detail(rb, xs[i] - shift_x + s);
        sb += vb;
        sbb += vb * vb;
        sab += row_a[i] * vb;
      }
    }
    return correlation_of(sb, sbb, sab, n, mean_a, var_a);
  };
  // Along the row first, then the rows either side at the best shift: the
  // boxes' rows are more certain than a mover's columns.
  Agreement best{-1.0, 0};
  for (int s = -kSearch; s <= kSearch; s++) {
    const double c = correlation_at(s, 0);
    // The shift nearest the pair's disparity wins a tie.
    if (c > best.correlation ||
        (c == best.correlation && std::abs(s) < std::abs(best.shift)))
      best = {c, s};
  }
  for (int t = -kSearchRows; t <= kSearchRows; t++)
    if (t != 0)
      best.correlation =
          std::max(best.correlation, correlation_at(best.shift, t));
  return best;
}

namespace {

// The rows of r0..r1 compared in an extremity's band x0..x1, up to kGrid
// spread evenly, into ys; how many.  A box's rows hold more than the
// extremity: beside a swinging arm, the rows of the head and legs show
// the background in the band, which is at another disparity and makes
// the mover's own edge look unconfirmed.  Only the rows on which the band
// moves are taken, unless too few do, and of them none that a camera's
// band crosses there (a tape): its stripes, at another disparity and of
// more contrast than most movers, would outweigh the mover's edge.
int extremity_rows(const StereoViews &views, int x0, int x1, int shift_x,
                   int shift_y, int r0, int r1, int (&ys)[kGrid]) {
  const FramePair &f = views.motion[0];
  const double moving_level = views.moving_level;
  std::vector<int> moving;
  if (moving_level > 0.0) {
    const int least = static_cast<int>(std::ceil(moving_level * (x1 - x0)));
    for (int y = r0; y < r1; y++) {
      if (views.bands[0].on_row(y, x0, x1) ||
          views.bands[1].on_row(y - shift_y, x0 - shift_x, x1 - shift_x))
        continue;
      const uint8_t *cur = f.cur_row(y), *ref = f.ref_row(y);
      int sum = 0;
      for (int x = x0; x < x1; x++) sum += std::abs(cur[x] - ref[x]);
      if (sum >= least) moving.push_back(y);
    }
  }
  const int n_moving = static_cast<int>(moving.size());
  if (n_moving >= kExtremityMinimumRows) {
    const int ny = std::min(kGrid, n_moving);
    for (int k = 0; k < ny; k++)
      ys[k] = moving[static_cast<size_t>((k + 0.5) * n_moving / ny)];
    return ny;
  }
  const int ny = std::min(kGrid, r1 - r0);
  for (int k = 0; k < ny; k++)
    ys[k] = r0 + static_cast<int>((k + 0.5) * (r1 - r0) / ny);
  return ny;
}

}  // namespace

Agreement extremity_agreement(const StereoViews &views, int side, double left_x,
                              double right_x, double y0, double y1,
                              double vertical_offset, int search) {
  search = std::clamp(search, 1, kWidestExtremitySearch);
  const FramePair &a = views.motion[0], &b = views.motion[1];
  const Agreement none{std::numeric_limits<double>::quiet_NaN(), 0};
  const int shift_x = static_cast<int>(std::lround(left_x - right_x));
  const int shift_y = static_cast<int>(std::lround(vertical_offset));
  // The band: kExtremityInside px into the mover, kExtremityOutside out.
  const int edge = static_cast<int>(std::lround(left_x));
  int x0 = side == 0 ? edge - kExtremityOutside : edge - kExtremityInside;
  int x1 = side == 0 ? edge + kExtremityInside : edge + kExtremityOutside;
  // Inside both pictures at every searched shift, with the gradient's
  // neighbours.
  x0 = std::max({x0, 1, shift_x + search + 1});
  x1 = std::min({x1, a.width - 1, b.width + shift_x - search - 1});
  const int r0 = std::max({static_cast<int>(std::ceil(y0)), 0, shift_y});
  const int r1 = std::min(
      {static_cast<int>(std::floor(y1)), a.height, b.height + shift_y});
  const int nx = x1 - x0;
  if (nx < kExtremityMinimumColumns || r1 - r0 < kExtremityMinimumRows)
    return none;
  int ys[kGrid];
  const int ny = extremity_rows(views, x0, x1, shift_x, shift_y, r0, r1, ys);
  const double n = nx * ny;
  // The extremity is the current frame's where the mover reaches out
  // there, the reference's where it left from there: in that frame the
  // band shows the mover itself, at the mover's disparity, whatever the
  // background behind it.  Both are tried.
  Agreement best = none;
  for (int reference = 0; reference < 2; reference++) {
    auto row_of = [reference](const FramePair &f, int y) {
      return reference ? f.ref_row(y) : f.cur_row(y);
    };
    int va[kGrid * kExtremityBand];
    int64_t sa = 0, saa = 0;
    for (int j = 0; j < ny; j++) {
      const uint8_t *row = row_of(a, ys[j]);
      for (int i = 0; i < nx; i++) {
        const int v = detail(row, x0 + i);
        va[j * nx + i] = v;
        sa += v;
        saa += v * v;
      }
    }
    const double mean_a = sa / n;
    const double var_a = saa / n - mean_a * mean_a;
    if (var_a < kMinimumTexture * kMinimumTexture) continue;
    // The right picture's band, wide enough for every shift, read once.
    const int span = nx + 2 * search;
    int vb_band[kGrid * (kExtremityBand + 2 * kWidestExtremitySearch)];
    for (int j = 0; j < ny; j++) {
      const uint8_t *row = row_of(b, ys[j] - shift_y);
      for (int u = 0; u < span; u++)
        vb_band[j * span + u] = detail(row, x0 - shift_x - search + u);
    }
    double curve[2 * kWidestExtremitySearch + 1];
    for (int t = -search; t <= search; t++) {
      // 32 bits hold the band's sums (above): a narrower, quicker loop.
      int32_t sb = 0, sbb = 0, sab = 0;
      for (int j = 0; j < ny; j++) {
        const int *vb_row = vb_band + j * span + t + search;
        for (int i = 0; i < nx; i++) {
          const int vb = vb_row[i];
          sb += vb;
          sbb += vb * vb;
          sab += va[j * nx + i] * vb;
        }
      }
      curve[t + search] = correlation_of(sb, sbb, sab, n, mean_a, var_a);
    }
    for (int t = -search; t <= search; t++) {
      const double c = curve[t + search];
      if (std::isfinite(best.correlation) &&
          (c < best.correlation ||
           (c == best.correlation && std::abs(t) >= std::abs(best.shift))))
        continue;
      best = {c, t, static_cast<double>(t)};
      if (std::abs(t) < search)
        best.peak =
            t + parabola_peak(curve[t + search - 1], c, curve[t + search + 1]);
    }
  }
  return best;
}

namespace {

// Below this standard deviation (grey levels) of the left camera's
// difference the box holds too little motion to have a shape.
constexpr double kMinimumMotionSpread = 4.0;

// A camera's signed difference, current - reference, over columns x0..x1
// and rows y0..y1 (inside the frames), row by row.  Signed: a mover's
// motion is two thin lines, where it arrives and where it left, a
// thickness apart; their signs differ, so that the shape does not fit
// one line over the other.
std::vector<int> difference(const FramePair &f, int x0, int x1, int y0,
                            int y1) {
  const int nx = x1 - x0;
  std::vector<int> out(static_cast<size_t>(nx) * (y1 - y0));
  for (int y = y0; y < y1; y++) {
    const uint8_t *cur = f.cur_row(y), *ref = f.ref_row(y);
    int *row = out.data() + static_cast<size_t>(y - y0) * nx;
    for (int x = x0; x < x1; x++) row[x - x0] = cur[x] - ref[x];
  }
  return out;
}

}  // namespace

Agreement shape_agreement(const StereoViews &views, const ReldispRegion &left,
                          double disparity, double vertical_offset) {
  const FramePair &a = views.motion[0], &b = views.motion[1];
  const Agreement none{std::numeric_limits<double>::quiet_NaN(), 0};
  const int shift_x = static_cast<int>(std::lround(disparity));
  const int shift_y = static_cast<int>(std::lround(vertical_offset));
  // The box, its partner inside the right frames at every searched shift.
  const int x0 = std::max({static_cast<int>(std::floor(left.x0)) - kShapeMargin,
                           0, shift_x + kShapeSearch});
  const int x1 = std::min({static_cast<int>(std::ceil(left.x1)) + kShapeMargin,
                           a.width, b.width + shift_x - kShapeSearch});
  const int y0 = std::max({static_cast<int>(std::floor(left.y0)) - kShapeMargin,
                           0, shift_y + kShapeSearchRows});
  const int y1 = std::min({static_cast<int>(std::ceil(left.y1)) + kShapeMargin,
                           a.height, b.height + shift_y - kShapeSearchRows});
  const int nx = x1 - x0, ny = y1 - y0;
  if (nx < kExtremityMinimumColumns || ny < kExtremityMinimumRows) return none;
  const std::vector<int> va = difference(a, x0, x1, y0, y1);
  // The right camera's, wide and tall enough for every shift, read once.
  const int bx0 = x0 - shift_x - kShapeSearch;
  const int by0 = y0 - shift_y - kShapeSearchRows;
  const int bnx = nx + 2 * kShapeSearch;
  const std::vector<int> vb =
      difference(b, bx0, bx0 + bnx, by0, by0 + ny + 2 * kShapeSearchRows);
  int64_t sa = 0, saa = 0;
  for (int v : va) {
    sa += v;
    saa += v * v;
  }
  const double n = static_cast<double>(nx) * ny;
  const double mean_a = sa / n;
  const double var_a = saa / n - mean_a * mean_a;
  if (var_a < kMinimumMotionSpread * kMinimumMotionSpread) return none;

  // The correlation with the right camera's difference moved by half px
  // (h / 2 px) and t rows: between whole pixels the neighbours' mean.  A
  // thin mover's lines fit their partners at whole pixels only where the
  // disparity is whole, and the parabola through whole-pixel fits pulls
  // the rest toward it (a bar at 5.5 px read 5.2).
  auto correlation_at = [&](int h, int t) {
    const int s = h >= 0 ? h / 2 : -((1 - h) / 2);
    const bool between = (h & 1) != 0;
    int64_t sb = 0, sbb = 0, sab = 0;
    for (int j = 0; j < ny; j++) {
      const int *row_a = va.data() + static_cast<size_t>(j) * nx;
      const int *row_b = vb.data() +
                         static_cast<size_t>(j + t + kShapeSearchRows) * bnx +
                         s + kShapeSearch;
      for (int i = 0; i < nx; i++) {
        // Twice the difference, so that the mean stays whole.
        const int v = between ? row_b[i] + row_b[i + 1] : 2 * row_b[i];
        sb += v;
        sbb += v * v;
        sab += row_a[i] * v;
      }
    }
    return correlation_of(sb, sbb, sab, n, mean_a, var_a);
  };
  // Every row offset: a narrow mover's box says little of its rows.
  double best_correlation = -1.0;
  int best_half = 0, best_rows = 0;
  for (int t = -kShapeSearchRows; t <= kShapeSearchRows; t++)
    for (int h = -2 * kShapeSearch; h <= 2 * kShapeSearch; h++) {
      const double c = correlation_at(h, t);
      // The shift nearest the pair's disparity wins a tie.
      if (c > best_correlation ||
          (c == best_correlation && std::abs(h) < std::abs(best_half))) {
        best_correlation = c;
        best_half = h;
        best_rows = t;
      }
    }
  // At the search's end the shift says kShapeSearch: no place.
  Agreement best{best_correlation, best_half / 2, 0.5 * best_half};
  if (std::abs(best_half) < 2 * kShapeSearch)
    best.peak = 0.5 * (best_half +
                       parabola_peak(correlation_at(best_half - 1, best_rows),
                                     best_correlation,
                                     correlation_at(best_half + 1, best_rows)));
  else
    best.shift = best_half > 0 ? kShapeSearch : -kShapeSearch;
  return best;
}

}  // namespace reldisp
