// SPDX-License-Identifier: LGPL-2.1-or-later

#include "motion-profile.hpp"

#include <algorithm>
#include <cmath>

namespace reldisp {

namespace {

double refine_low_edge(const float *mass, int first, int last, int radius) {
  const int end = std::min(first + radius, last);
  float plateau = 0.0f;
  for (int i = first; i <= end; i++) plateau = std::max(plateau, mass[i]);
  const float half = plateau * 0.5f;

  int i = first;
  if (mass[i] >= half) {
    while (i > 0 && mass[i - 1] >= half) i--;
  } else {
    while (i < end && mass[i] < half) i++;
  }
  if (i == 0) return 0.0;
  const double below = mass[i - 1];
  const double above = mass[i];
  // Pixel i's centre is at i + 0.5; the edge is where the profile crosses
  // half its plateau, which for a symmetric filter is the unblurred edge.
  return i - 0.5 + (half - below) / (above - below);
}

double refine_high_edge(const float *mass, int n, int first, int last,
                        int radius) {
  const int start = std::max(last - radius, first);
  float plateau = 0.0f;
  for (int i = start; i <= last; i++) plateau = std::max(plateau, mass[i]);
  const float half = plateau * 0.5f;

  int i = last;
  if (mass[i] >= half) {
    while (i < n - 1 && mass[i + 1] >= half) i++;
  } else {
    while (i > start && mass[i] < half) i--;
  }
  if (i == n - 1) return n;
  const double above = mass[i];
  const double below = mass[i + 1];
  return i + 0.5 + (above - half) / (above - below);
}

}  // namespace

bool profile_extremities(const int32_t *count, const float *mass, int n,
                         int min_pixels, int search_radius, int &first,
                         int &last, double &lo, double &hi) {
  first = -1;
  for (int i = 0; i < n; i++) {
    if (count[i] >= min_pixels) {
      first = i;
      break;
    }
  }
  if (first < 0) return false;
  last = first;
  for (int i = n - 1; i > first; i--) {
    if (count[i] >= min_pixels) {
      last = i;
      break;
    }
  }
  lo = refine_low_edge(mass, first, last, search_radius);
  hi = refine_high_edge(mass, n, first, last, search_radius);
  return true;
}

namespace {

// Samples a Gaussian within 2 sigma and quantises it to integer weights with
// the given sum; the centre takes the rounding so the kernel stays symmetric
// and sums exactly, which keeps half-plateau crossings unbiased.
std::vector<uint16_t> quantised_gaussian(double sigma, int radius, int sum) {
  std::vector<double> g(2 * radius + 1);
  double total = 0.0;
  for (int k = -radius; k <= radius; k++)
    total += g[k + radius] =
        sigma > 0.0 ? std::exp(-0.5 * k * k / (sigma * sigma)) : 1.0;
  std::vector<uint16_t> w(g.size());
  int outer = 0;
  for (int k = 1; k <= radius; k++) {
    const int v = static_cast<int>(std::lround(g[radius + k] / total * sum));
    w[radius + k] = w[radius - k] = static_cast<uint16_t>(v);
    outer += 2 * v;
  }
  w[radius] = static_cast<uint16_t>(sum - outer);
  return w;
}

}  // namespace

int filter_radius(double sigma) {
  return sigma > 0.0 ? static_cast<int>(std::ceil(2.0 * sigma)) : 0;
}

std::vector<uint16_t> filter_weights(double sigma, int sum) {
  return quantised_gaussian(sigma, filter_radius(sigma), sum);
}

void MotionFilter::prepare(double new_sigma) {
  if (new_sigma == sigma) return;
  sigma = new_sigma;
  radius = filter_radius(sigma);
  weights_h = filter_weights(sigma, kHorizontalWeightSum);
  weights_v = filter_weights(sigma, kVerticalWeightSum);
  double eh = 0.0, ev = 0.0;
  for (uint16_t w : weights_h) eh += (w / 256.0) * (w / 256.0);
  for (uint16_t w : weights_v) ev += (w / 64.0) * (w / 64.0);
  energy = eh * ev;
}

uint32_t RegionProfiler::project_box(const ProfileInput &in,
                                     const PixelBox &box, int label,
                                     const Span &span, const Sums &sums,
                                     uint8_t *mask, int mask_stride) {
  const FramePair &pair = in.pair;
  const int w = pair.width, h = pair.height;
  const int r = in.filter->radius;
  const int x0 = span.x0, x1 = span.x1, y0 = span.y0, y1 = span.y1;
  const Thresholds thresholds = in.thresholds;
  const int taps = 2 * r + 1;
  const int bw = x1 - x0;
  // Byte i of a padded row is column first_x + i.
  const int first_x = x0 - r;
  const int diff_x0 = std::max(0, first_x);
  const int diff_x1 = std::min(w, x1 + r);

  // Each raw ring row is the padded difference row the horizontal filter
  // reads: the difference is written once, where it is used.
  const size_t padded_width = static_cast<size_t>(bw) + 2 * r;
  raw_ring_.resize(static_cast<size_t>(taps) * padded_width);
  ring_.resize(static_cast<size_t>(taps) * bw);
  filtered_row_.resize(bw);
  mask_row_.resize(bw);

  int next_row = std::max(0, y0 - r);
  uint32_t moving = 0;
  for (int y = y0; y < y1; y++) {
    const int needed = std::min(y + r, h - 1);
    for (; next_row <= needed; next_row++) {
      const size_t slot = static_cast<size_t>(next_row % taps);
      uint8_t *padded = raw_ring_.data() + slot * padded_width;
      uint8_t *diff = padded + (diff_x0 - first_x);
      kernels_.difference(pair.cur_row(next_row) + diff_x0,
                          pair.ref_row(next_row) + diff_x0, in.gain_q8, diff,
                          diff_x1 - diff_x0);
      // Outside the frame the filter sees the edge pixel repeated.
      for (int i = 0; i < diff_x0 - first_x; i++) padded[i] = diff[0];
      for (int i = diff_x1 - first_x; i < bw + 2 * r; i++)
        padded[i] = diff[diff_x1 - diff_x0 - 1];
      kernels_.filter_row(padded, in.filter->weights_h.data(), taps, bw,
                          ring_.data() + slot * bw);
    }

    const uint16_t *rows[kMaxTaps];
    for (int k = -r; k <= r; k++) {
      const int j = std::clamp(y + k, 0, h - 1);
      rows[k + r] = ring_.data() + static_cast<size_t>(j % taps) * bw;
    }
    const uint8_t *raw =
        raw_ring_.data() + static_cast<size_t>(y % taps) * padded_width + r;
    uint16_t *filtered = filtered_row_.data();
    uint32_t mass = 0;
    int count;
    if (!box.shared && !mask) {
      // The common case in one pass: no pixel to take away, no mask.
      count = kernels_.filter_column_and_project(
          rows, in.filter->weights_v.data(), taps, raw, bw,
          thresholds.filtered_q8, thresholds.raw_minimum, sums.column_count,
          sums.column_mass, &mass, filtered);
    } else {
      kernels_.filter_column(rows, in.filter->weights_v.data(), taps, bw,
                             filtered);
      if (box.shared) {
        // Pixels of another region in this box are not this region's.
        const uint16_t *labels =
            in.block_labels +
            static_cast<size_t>(y / kBlockSize) * in.grid->blocks_x();
        for (int i = 0; i < bw; i++)
          if (labels[(x0 + i) / kBlockSize] != label) filtered[i] = 0;
      }
      uint8_t *mask_row =
          mask ? (box.shared
                      ? mask_row_.data()
                      : mask + static_cast<ptrdiff_t>(y) * mask_stride + x0)
               : nullptr;
      count = kernels_.threshold_and_project(
          filtered, raw, bw, thresholds.filtered_q8, thresholds.raw_minimum,
          sums.column_count, sums.column_mass, &mass, mask_row);
    }
    if (mask && box.shared) {
      uint8_t *out = mask + static_cast<ptrdiff_t>(y) * mask_stride + x0;
      for (int i = 0; i < bw; i++) out[i] |= mask_row_[i];
    }
    if (sums.row_count) {
      sums.row_count[y - y0] = count;
      sums.row_mass[y - y0] = static_cast<float>(mass);
    }
    moving += static_cast<uint32_t>(count);
  }
  return moving;
}

namespace {

// The index of the first (last) entry of count[from, to) reaching minimum,
// or -1.
template <typename Count>
int first_reaching(const Count *count, int from, int to, int minimum) {
  for (int i = from; i < to; i++)
    if (count[i] >= minimum) return i;
  return -1;
}

template <typename Count>
int last_reaching(const Count *count, int from, int to, int minimum) {
  for (int i = to - 1; i >= from; i--)
    if (count[i] >= minimum) return i;
  return -1;
}

}  // namespace

uint32_t RegionProfiler::project_bands(const ProfileInput &in,
                                       const PixelBox &box, int label,
                                       const MotionSettings &settings) {
  const int bw = box.x1 - box.x0, bh = box.y1 - box.y0;
  // A band must reach this far past the first moving column (row) for the
  // sub-pixel search.
  const int room = in.filter->radius + 3;
  uint16_t *counts = column_count16_.data();
  uint32_t *masses = column_mass32_.data();
  // Strips of columns in one call each, where no pixel is another
  // region's; row sums are added, so they start from zero.
  const kernels::StripInput strip{in.pair.cur,
                                  in.pair.cur_stride,
                                  in.pair.ref,
                                  in.pair.ref_stride,
                                  in.pair.width,
                                  in.pair.height,
                                  in.gain_q8,
                                  in.filter->weights_h.data(),
                                  in.filter->weights_v.data(),
                                  in.filter->radius,
                                  in.thresholds.filtered_q8,
                                  in.thresholds.raw_minimum};
  auto project = [&](int x0, int x1, int y0, int y1, uint16_t *column_count,
                     uint32_t *column_mass, int32_t *row_count,
                     float *row_mass) {
    if (box.shared) {
      project_box(in, box, label,
                  {box.x0 + x0, box.x0 + x1, box.y0 + y0, box.y0 + y1},
                  {column_count, column_mass, row_count, row_mass}, nullptr, 0);
      return;
    }
    // Row masses are added up in integers, and made floats once.
    uint32_t *row_mass32 = nullptr;
    if (row_count) {
      std::fill(row_count, row_count + (y1 - y0), 0);
      band_row_mass32_.assign(y1 - y0, 0);
      row_mass32 = band_row_mass32_.data();
    }
    for (int x = x0; x < x1; x += kernels::kStripWidth)
      kernels_.project_strip(strip, box.x0 + x,
                             std::min(kernels::kStripWidth, x1 - x),
                             box.y0 + y0, box.y0 + y1, column_count + (x - x0),
                             column_mass + (x - x0), row_count, row_mass32);
    if (row_count)
      for (int y = 0; y < y1 - y0; y++)
        row_mass[y] = static_cast<float>(row_mass32[y]);
  };

  // Strips of columns from the left until the left-most moving column is
  // found with room behind it; the same from the right.
  int left = 0, right = bw;
  while (left < right) {
    const int end = std::min(right, left + kBandWidth);
    project(left, end, 0, bh, counts + left, masses + left, nullptr, nullptr);
    left = end;
    const int f = first_reaching(counts, 0, left, settings.min_pixels);
    if (f >= 0 && left >= f + room) break;
  }
  while (right > left) {
    const int start = std::max(left, right - kBandWidth);
    project(start, right, 0, bh, counts + start, masses + start, nullptr,
            nullptr);
    right = start;
    const int l = last_reaching(counts, right, bw, settings.min_pixels);
    if (l >= 0 && right <= l - room) break;
  }

  int moving_columns = 0;
  for (int x = 0; x < bw; x++)
    moving_columns += counts[x] >= settings.min_pixels;
  const int row_minimum =
      std::max(1, std::min(settings.min_pixels, moving_columns));

  // Strips of rows from the top and the bottom, across the whole box; their
  // column sums are not needed.
  band_count16_.assign(bw, 0);
  band_mass32_.assign(bw, 0);
  int top = 0, bottom = bh;
  while (top < bottom) {
    const int end = std::min(bottom, top + kBandWidth);
    project(0, bw, top, end, band_count16_.data(), band_mass32_.data(),
            row_count_.data() + top, row_mass_.data() + top);
    top = end;
    const int f = first_reaching(row_count_.data(), 0, top, row_minimum);
    if (f >= 0 && top >= f + room) break;
  }
  while (bottom > top) {
    const int start = std::max(top, bottom - kBandWidth);
    project(0, bw, start, bottom, band_count16_.data(), band_mass32_.data(),
            row_count_.data() + start, row_mass_.data() + start);
    bottom = start;
    const int l = last_reaching(row_count_.data(), bottom, bh, row_minimum);
    if (l >= 0 && bottom <= l - room) break;
  }

  // The bands' moving pixels are counted: the column bands' in their
  // columns, the row bands' in the columns between.
  uint32_t moving = 0;
  for (int x = 0; x < bw; x++)
    moving += x < left || x >= right ? counts[x] : band_count16_[x];
  if (left >= right || top >= bottom) return moving;
  // The interior was not filtered: its moving pixels are estimated from the
  // coarse pass, as the region's moving-block area inside it times the
  // share of that area that moves in the bands.
  const int rects[2][4] = {
      {box.x0 + left, box.x0 + right, box.y0 + top, box.y0 + bottom},
      {box.x0, box.x1, box.y0, box.y1}};
  uint64_t areas[2];
  if (box.shared) {
    in.grid->moving_block_areas(label, rects, 2, areas);
  } else {
    // No other region's blocks lie in a box nothing else overlaps.
    areas[0] = in.grid->moving_block_area(rects[0]);
    areas[1] = in.grid->moving_block_area(rects[1]);
  }
  const uint64_t inside = areas[0], in_box = areas[1];
  const uint64_t in_bands = in_box - inside;
  const double share =
      in_bands > 0 ? std::min(1.0, static_cast<double>(moving) / in_bands)
                   : 1.0;
  return moving + static_cast<uint32_t>(std::lround(share * inside));
}

bool RegionProfiler::measure(const ProfileInput &in, const PixelBox &box,
                             int label, const MotionSettings &settings,
                             uint8_t *mask, int mask_stride,
                             ReldispRegion &region) {
  const int w = in.pair.width, h = in.pair.height;
  const int bw = box.x1 - box.x0, bh = box.y1 - box.y0;
  column_count16_.assign(bw, 0);
  column_mass32_.assign(bw, 0);
  row_count_.assign(bh, 0);
  row_mass_.assign(bh, 0.0f);

  // A large region needs the full-resolution pass only near its edges,
  // where its extremities are; a mask needs every pixel.
  const bool banded = !mask && bw >= kBandedMinimum && bh >= kBandedMinimum;
  const uint32_t moving =
      banded ? project_bands(in, box, label, settings)
             : project_box(in, box, label, {box.x0, box.x1, box.y0, box.y1},
                           {column_count16_.data(), column_mass32_.data(),
                            row_count_.data(), row_mass_.data()},
                           mask, mask_stride);
  if (moving < static_cast<uint32_t>(std::max(1, settings.min_area)))
    return false;

  column_count_.resize(bw);
  column_mass_.resize(bw);
  int moving_columns = 0;
  for (int x = 0; x < bw; x++) {
    column_count_[x] = column_count16_[x];
    column_mass_[x] = static_cast<float>(column_mass32_[x]);
    moving_columns += column_count_[x] >= settings.min_pixels;
  }

  const int search_radius = in.filter->radius + 2;
  int first_column, last_column, first_row, last_row;
  double x0, x1, y0, y1;
  if (!profile_extremities(column_count_.data(), column_mass_.data(), bw,
                           settings.min_pixels, search_radius, first_column,
                           last_column, x0, x1))
    return false;
  // Motion only a column or two wide (a slow edge moving less than a pixel)
  // puts fewer than min_pixels in any row: a row then needs a moving pixel
  // in as many columns as move.
  const int row_minimum =
      std::max(1, std::min(settings.min_pixels, moving_columns));
  if (!profile_extremities(row_count_.data(), row_mass_.data(), bh, row_minimum,
                           search_radius, first_row, last_row, y0, y1))
    return false;

  const int margin = settings.border_margin;
  region.x0 = box.x0 + x0;
  region.x1 = box.x0 + x1;
  region.y0 = box.y0 + y0;
  region.y1 = box.y0 + y1;
  region.moving_pixels = moving;
  region.left_at_border = box.x0 + first_column <= margin;
  region.right_at_border = w - 1 - (box.x0 + last_column) <= margin;
  region.top_at_border = box.y0 + first_row <= margin;
  region.bottom_at_border = h - 1 - (box.y0 + last_row) <= margin;
  region.left_divided = region.right_divided = 0;
  region.object = -1;
  return true;
}

}  // namespace reldisp
