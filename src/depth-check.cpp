// SPDX-License-Identifier: LGPL-2.1-or-later

#include "depth-check.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdlib>

namespace reldisp {

namespace {

// The pictures are matched reduced to about this width: a strip's
// disparity needs only to tell movers at other depths apart, the
// extremities themselves are measured at full resolution.
constexpr int kReducedWidth = 320;
// A strip's width (reduced px).  A pair's check matches every row of its
// strips: the extremity of a tall region (a walker and the floor's
// shadows) may be a hand a few rows high, and the tape's repeating stripes
// tell their depth only over all of them (with 16 or 64 rows sampled
// across the box, a pair of the crowd's 20 s is off by more than 5 px).
// Cutting a region matches strips all across it, and samples at most
// kMostCutRows rows of each.  More rows find more cuts (13 objects of the
// crowd off by more than 1 px in 20 s with 64 rows, 21 with 16), but
// before the cameras' time offset is known a walker's swinging limbs part
// its two pairs too, and more cuts leave the offset's estimator fewer
// two-sided objects to learn from (known after 18 s instead of 10 in
// core/timing/skew-estimated with 64 rows).
constexpr int kStripColumns = 4;
constexpr int kMostCutRows = 16;
// Finding the movers inside a region samples a strip with too few moving
// samples again over at most kMostSparseRows rows: a far figure moving
// across a plain wall shows its outline only, and a tall region left its
// strips two or three moving samples each (the crowd's third figure,
// behind the barrier tape, measured in 77 % of its frames, 83 % with 64
// rows).  Strips that tell at the cut's rows are not sampled again: the
// nearest figure's shirt stripes fit at more depths over more rows.  Only
// where the cut samples one row in kLeastResampledStep or fewer: in `two`
// the far figure's pieces, 60 rows high, became movers of their own and
// its track id held in 228 of 257 frames instead of 252.
constexpr int kMostSparseRows = 64;
constexpr int kLeastResampledStep = 4;
// What pairing a moving pixel with a still one costs beyond the pictures'
// difference (grey levels): a mover's pixels pair with moving pixels.
constexpr int kStillPenalty = 20;
// Outside the other picture, a sample pairs with nothing.
constexpr int kOutsideCost = 64;
// A strip needs this many moving samples to tell.
constexpr int kLeastSamples = 12;
// Another disparity is clearly better when the pair's costs this much
// more.
constexpr double kClearlyBetter = 1.15;
// The strips looked at inward of an extremity, and how many of them must
// tell.  The outermost strip of a trailing edge shows the background the
// mover uncovered: a strip further in shows the mover.
constexpr int kInwardStrips = 4;
constexpr int kLeastTelling = 2;
// A strip bears a pair out within this many reduced px or this fraction
// of the disparity (the reduced match's own error is a reduced px).
constexpr double kAgreePixels = 1.5;
constexpr double kAgreeFraction = 0.15;
// A run of strips at one depth goes on across at most this many strips
// that tell nothing.
constexpr int kRunGap = 4;

// A gap between two movers is at least this many reduced columns (6 px at
// 640x480) on which at most kGapMovingSamples samples of the box's rows
// move (the sensor noise's, a thin band crossing it).
constexpr int kLeastGapColumns = 3;
constexpr int kGapMovingSamples = 2;

// A sample as kept: whether it moves (bit 8) and its luma (bits 0-7).
constexpr uint16_t kMovingBit = 1u << 8;
// Samples are read a run of this many reduced columns of a row at a time:
// a strip's window in the other view covers the disparity range, and a
// run read together costs about what one read alone does.
constexpr int kChunkColumns = 16;

double agreement(double d) {
  return std::max(kAgreePixels, kAgreeFraction * std::fabs(d));
}

// Where to cut a row of strips, each +1 (the first mover's side), -1 (the
// other's) or 0 (neither): the first cut that most strips stand on the
// right side of.  before: the +1 strips before it; after: the -1 strips
// from it on.
int best_cut(const std::vector<int> &sides, int &before, int &after) {
  const int n = static_cast<int>(sides.size());
  int cut_at = 0, best_score = INT_MIN, score = 0;
  for (int s = 0; s < n; s++) score -= sides[s];  // cut at 0: all after
  for (int cut = 0; cut <= n; cut++) {
    if (score > best_score) {
      best_score = score;
      cut_at = cut;
    }
    if (cut < n) score += 2 * sides[cut];
  }
  before = after = 0;
  for (int s = 0; s < n; s++) {
    before += s < cut_at && sides[s] == 1;
    after += s >= cut_at && sides[s] == -1;
  }
  return cut_at;
}

}  // namespace

void DepthCheck::prepare(const StereoViews &views,
                         const double (&thresholds)[2],
                         const DepthSearch &search) {
  views_ = &views;
  thresholds_[0] = thresholds[0];
  thresholds_[1] = thresholds[1];
  const int width = views.left.width, height = views.left.height;
  scale_ = std::max(2, (width + kReducedWidth / 2) / kReducedWidth);
  const int f = scale_;
  width_ = width / f;
  height_ = height / f;
  min_d_ = static_cast<int>(std::floor(search.min_disparity / f));
  max_d_ = static_cast<int>(std::ceil(search.max_disparity / f));
  row_offset_ = static_cast<int>(std::lround(search.vertical_offset / f));
  // A new frame: every sample read is stale.  The chunks' frames are
  // cleared only when the size changes or the frame count wraps, not each
  // frame.
  chunks_per_row_ = (width_ + kChunkColumns - 1) / kChunkColumns;
  const size_t size = static_cast<size_t>(width_) * height_;
  const size_t chunks = static_cast<size_t>(chunks_per_row_) * height_;
  if (++frame_ == 0 || chunk_frame_[0].size() != chunks) {
    frame_ = 1;
    for (int c = 0; c < 2; c++) {
      chunk_frame_[c].assign(chunks, 0u);
      samples_[c].assign(size, 0u);
    }
  }
}

// The strips' windows in the other view overlap: each sample is read once
// a frame, with the rest of its chunk.
const uint16_t *DepthCheck::sample_row(int camera, int y, int x0, int x1) {
  uint32_t *frames =
      chunk_frame_[camera].data() + static_cast<size_t>(y) * chunks_per_row_;
  for (int c = x0 / kChunkColumns; x0 < x1 && c * kChunkColumns < x1; c++) {
    if (frames[c] == frame_) continue;
    read_chunk(camera, y, c);
    frames[c] = frame_;
  }
  return samples_[camera].data() + static_cast<size_t>(y) * width_;
}

// Each sample is the 2x2 pixels at the middle of its reduced pixel:
// enough to average the noise a little, and reading a few pixels instead
// of all of them.
void DepthCheck::read_chunk(int camera, int y, int chunk) {
  const ReldispPlane &plane = camera == 0 ? views_->left : views_->right;
  const FramePair &pair = views_->motion[camera];
  const int py = y * scale_ + scale_ / 2 - 1;
  const uint8_t *picture[2], *cur[2], *ref[2];
  for (int dy = 0; dy < 2; dy++) {
    picture[dy] = plane.data + static_cast<ptrdiff_t>(py + dy) * plane.stride;
    cur[dy] = pair.cur_row(py + dy);
    ref[dy] = pair.ref_row(py + dy);
  }
  const double moving_difference = 4.0 * thresholds_[camera];
  uint16_t *out = samples_[camera].data() + static_cast<size_t>(y) * width_;
  const int x_end = std::min(width_, (chunk + 1) * kChunkColumns);
  for (int x = chunk * kChunkColumns; x < x_end; x++) {
    const int px = x * scale_ + scale_ / 2 - 1;
    int luma = 0, difference = 0;
    for (int dy = 0; dy < 2; dy++)
      for (int dx = 0; dx < 2; dx++) {
        luma += picture[dy][px + dx];
        difference += std::abs(cur[dy][px + dx] - ref[dy][px + dx]);
      }
    out[x] = static_cast<uint16_t>(
        luma / 4 | (difference >= moving_difference ? kMovingBit : 0));
  }
}

DepthCheck::Box DepthCheck::reduced_box(const ReldispRegion &g) const {
  const int f = scale_;
  Box b;
  b.x0 = std::clamp(static_cast<int>(g.x0) / f, 0, width_);
  b.x1 = std::clamp(static_cast<int>(std::ceil(g.x1)) / f, b.x0, width_);
  b.y0 = std::clamp(static_cast<int>(g.y0) / f, 0, height_);
  b.y1 = std::clamp(static_cast<int>(std::ceil(g.y1)) / f, b.y0, height_);
  return b;
}

int DepthCheck::strip_costs(int camera, int a, const Box &box, int k0, int k1,
                            int row_step) {
  const int n_d = k1 - k0 + 1;
  // The left view is matched at x - d, the right one at x + d; the other
  // view's columns of the strip are read once per row into a window.
  const int row_shift = camera == 0 ? -row_offset_ : row_offset_;
  const int other = 1 - camera;
  const int window = kStripColumns + n_d - 1;
  // The window's first column: the strip's column a at the smallest
  // disparity for the right view, the largest for the left one.
  const int first = camera == 0 ? a - k1 : a + k0;
  other_luma_.resize(window);
  other_mismatch_.resize(window);
  costs_.assign(n_d, 0u);
  int samples = 0;
  for (int y = box.y0; y < box.y1; y += row_step) {
    const int oy = y + row_shift;
    if (oy < 0 || oy >= height_) continue;
    const uint16_t *own_row = sample_row(camera, y, a, a + kStripColumns);
    const uint16_t *other_row = nullptr;
    for (int x = a; x < a + kStripColumns; x++) {
      if (!(own_row[x] & kMovingBit)) continue;
      const int own_luma = own_row[x] & 0xff;
      if (!other_row) {
        // The window's samples inside the other picture are [inside0,
        // inside1); the loops apart so that the middle one vectorises.
        const int inside0 = std::clamp(-first, 0, window);
        const int inside1 = std::clamp(width_ - first, inside0, window);
        other_row = sample_row(other, oy, first + inside0, first + inside1);
        // Outside the other picture, a sample pairs with nothing.
        auto outside = [&](int w0, int w1) {
          std::fill(other_luma_.begin() + w0, other_luma_.begin() + w1,
                    own_luma);
          std::fill(other_mismatch_.begin() + w0, other_mismatch_.begin() + w1,
                    kOutsideCost);
        };
        outside(0, inside0);
        for (int w = inside0; w < inside1; w++) {
          const uint16_t o = other_row[first + w];
          other_luma_[w] = o & 0xff;
          other_mismatch_[w] = o & kMovingBit ? 0 : kStillPenalty;
        }
        outside(inside1, window);
      }
      samples++;
      // Cost i is disparity k0 + i; the left view reads the window from
      // its right end (the largest disparity first).
      for (int i = 0; i < n_d; i++) {
        const int w = camera == 0 ? (x - a) + (k1 - k0 - i) : (x - a) + i;
        costs_[i] += static_cast<uint32_t>(std::abs(own_luma - other_luma_[w]) +
                                           other_mismatch_[w]);
      }
    }
  }
  return samples;
}

// The least cost of costs_ (from k0) within allowed of d (reduced px), or
// beyond it.
uint32_t DepthCheck::least_cost(int k0, double d, double allowed,
                                bool near) const {
  uint32_t best = UINT32_MAX;
  for (size_t i = 0; i < costs_.size(); i++)
    if ((std::fabs(k0 + static_cast<double>(i) - d) <= allowed) == near)
      best = std::min(best, costs_[i]);
  return best;
}

bool DepthCheck::search_window(double lo, double hi, int &k0, int &k1) const {
  k0 = std::max(min_d_, static_cast<int>(std::floor(lo)));
  k1 = std::min(max_d_, static_cast<int>(std::ceil(hi)));
  return k1 >= k0;
}

bool DepthCheck::ready() const {
  return views_ && width_ >= kStripColumns && height_ >= 1;
}

int DepthCheck::row_step(const Box &box, int most_rows) {
  return std::max(1, (box.y1 - box.y0 + most_rows - 1) / most_rows);
}

template <typename Telling>
void DepthCheck::each_inward_strip(int camera, int side, const Box &box, int k0,
                                   int k1, Telling &&telling) {
  for (int s = 0; s < kInwardStrips; s++) {
    const int a = side == 0 ? box.x0 + s * kStripColumns
                            : box.x1 - (s + 1) * kStripColumns;
    if (a < box.x0 || a + kStripColumns > box.x1) return;
    if (strip_costs(camera, a, box, k0, k1, 1) < kLeastSamples) continue;
    if (telling()) return;
  }
}

bool DepthCheck::contradicts(int camera, int side, const ReldispRegion &g,
                             double disparity) {
  if (!ready()) return false;
  const Box box = reduced_box(g);
  const double d = disparity / scale_;
  const double allowed = agreement(d);
  // Over the whole disparity range: the other mover may be anywhere in it
  // (a near walker's edge paired with the far tape's, 139 px for 12.7,
  // where within 32 px of 139 the tape's stripes fit as well).
  int k0, k1;
  if (!search_window(min_d_, max_d_, k0, k1)) return false;
  int refuting = 0;
  bool kept = false;
  each_inward_strip(camera, side, box, k0, k1, [&] {
    const uint32_t at = least_cost(k0, d, allowed, true);
    const uint32_t elsewhere = least_cost(k0, d, allowed, false);
    // One strip that shows the mover at this depth is enough to keep it.
    kept = at <= elsewhere;
    if (at >= kClearlyBetter * elsewhere) refuting++;
    return kept;
  });
  return !kept && refuting >= kLeastTelling;
}

DepthCheck::Support DepthCheck::support(int camera, int side,
                                        const ReldispRegion &g,
                                        double disparity) {
  if (!ready()) return Support::kUntold;
  const Box box = reduced_box(g);
  const double d = disparity / scale_;
  const double allowed = agreement(d);
  int k0, k1;
  if (!search_window(min_d_, max_d_, k0, k1)) return Support::kUntold;
  Support found = Support::kUntold;
  each_inward_strip(camera, side, box, k0, k1, [&] {
    const uint32_t at = least_cost(k0, d, allowed, true);
    const uint32_t elsewhere = least_cost(k0, d, allowed, false);
    // Not a tie: a texture that repeats fits as well a period away.
    found = elsewhere > at && elsewhere >= kClearlyBetter * at
                ? Support::kBorne
                : Support::kDoubted;
    return found == Support::kBorne;
  });
  return found;
}

int DepthCheck::prefers(int camera, int side, const ReldispRegion &g,
                        double first, double second) {
  if (!ready()) return 0;
  const Box box = reduced_box(g);
  const double d1 = first / scale_, d2 = second / scale_;
  int k0, k1;
  if (!search_window(std::min(d1, d2) - kAgreePixels,
                     std::max(d1, d2) + kAgreePixels, k0, k1))
    return 0;
  int votes = 0;
  each_inward_strip(camera, side, box, k0, k1, [&] {
    const uint32_t at1 = least_cost(k0, d1, kAgreePixels, true);
    const uint32_t at2 = least_cost(k0, d2, kAgreePixels, true);
    if (at2 > at1 && at2 >= kClearlyBetter * at1) votes++;
    if (at1 > at2 && at1 >= kClearlyBetter * at2) votes--;
    return false;
  });
  return (votes > 0) - (votes < 0);
}

double DepthCheck::divide(const ReldispRegion &g, double left_disparity,
                          double right_disparity) {
  if (!ready()) return NAN;
  const Box box = reduced_box(g);
  const double dl = left_disparity / scale_, dr = right_disparity / scale_;
  const double allowed_l = agreement(dl), allowed_r = agreement(dr);
  int k0, k1;
  if (!search_window(std::min(dl - allowed_l, dr - allowed_r),
                     std::max(dl + allowed_l, dr + allowed_r), k0, k1))
    return NAN;
  // Each strip's side: +1 the left mover's disparity fits clearly better,
  // -1 the right mover's, 0 neither.
  const int n = (box.x1 - box.x0) / kStripColumns;
  const int row_step = DepthCheck::row_step(box, kMostCutRows);
  std::vector<int> sides(n, 0);
  for (int s = 0; s < n; s++) {
    const int a = box.x0 + s * kStripColumns;
    if (strip_costs(RELDISP_CAMERA_LEFT, a, box, k0, k1, row_step) <
        kLeastSamples)
      continue;
    const uint32_t l = least_cost(k0, dl, allowed_l, true);
    const uint32_t r = least_cost(k0, dr, allowed_r, true);
    if (r >= kClearlyBetter * l) sides[s] = 1;
    if (l >= kClearlyBetter * r) sides[s] = -1;
  }
  // The left mover's strips before the cut, the right mover's after it.
  int left_found, right_found;
  const int cut = best_cut(sides, left_found, right_found);
  if (left_found < kLeastTelling || right_found < kLeastTelling) return NAN;
  return static_cast<double>((box.x0 + cut * kStripColumns) * scale_);
}

bool DepthCheck::gap(const ReldispRegion &g, double x0, double x1,
                     double &gap_x0, double &gap_x1) {
  if (!ready()) return false;
  const Box box = reduced_box(g);
  const int a = std::max(box.x0, static_cast<int>(std::ceil(x0 / scale_)));
  const int b = std::min(box.x1, static_cast<int>(x1 / scale_));
  if (b - a < kLeastGapColumns) return false;
  std::vector<int> moving(b - a, 0);
  for (int y = box.y0; y < box.y1; y++) {
    const uint16_t *row = sample_row(RELDISP_CAMERA_LEFT, y, a, b);
    for (int x = a; x < b; x++) moving[x - a] += (row[x] & kMovingBit) != 0;
  }
  int widest = 0, widest_end = 0, run = 0;
  for (int i = 0; i < b - a; i++) {
    run = moving[i] <= kGapMovingSamples ? run + 1 : 0;
    if (run > widest) {
      widest = run;
      widest_end = i + 1;
    }
  }
  if (widest < kLeastGapColumns) return false;
  gap_x0 = static_cast<double>((a + widest_end - widest) * scale_);
  gap_x1 = static_cast<double>((a + widest_end) * scale_);
  return true;
}

double DepthCheck::reach(const ReldispRegion &g, int side, double disparity) {
  if (!ready()) return NAN;
  const Box box = reduced_box(g);
  const double d = disparity / scale_;
  const double allowed = agreement(d);
  // Over the whole range: what lies beyond the mover may be at any depth.
  int k0, k1;
  if (!search_window(min_d_, max_d_, k0, k1)) return NAN;
  const int n = (box.x1 - box.x0) / kStripColumns;
  const int row_step = DepthCheck::row_step(box, kMostCutRows);
  // Each strip, counted from the extremity inward: +1 it fits the pair's
  // disparity best, -1 another one clearly better, 0 neither or too few
  // moving samples.
  std::vector<int> sides(n, 0);
  for (int s = 0; s < n; s++) {
    const int a = side == 0 ? box.x0 + s * kStripColumns
                            : box.x1 - (s + 1) * kStripColumns;
    if (strip_costs(RELDISP_CAMERA_LEFT, a, box, k0, k1, row_step) <
        kLeastSamples)
      continue;
    const uint32_t at = least_cost(k0, d, allowed, true);
    const uint32_t elsewhere = least_cost(k0, d, allowed, false);
    if (at <= elsewhere) sides[s] = 1;
    if (at >= kClearlyBetter * elsewhere) sides[s] = -1;
  }
  // The mover's strips before the cut, the others after it; the first
  // such cut from the extremity, so that the box claims no more than the
  // strips show of the mover.
  int mover, others;
  const int cut = best_cut(sides, mover, others);
  if (mover < kLeastTelling || others < kLeastTelling) return NAN;
  const int column =
      side == 0 ? box.x0 + cut * kStripColumns : box.x1 - cut * kStripColumns;
  return static_cast<double>(column * scale_);
}

std::vector<DepthCheck::Run> DepthCheck::runs(const ReldispRegion &g,
                                              int least_strips) {
  std::vector<Run> found;
  if (!ready()) return found;
  const Box box = reduced_box(g);
  int k0, k1;
  if (!search_window(min_d_, max_d_, k0, k1)) return found;
  const int n = (box.x1 - box.x0) / kStripColumns;
  const int row_step = DepthCheck::row_step(box, kMostCutRows);
  const int sparse_row_step = DepthCheck::row_step(box, kMostSparseRows);
  // Each strip's disparity where one fits clearly better than any other
  // beyond the agreement (reduced px), NaN where none does, and whether
  // it moves at all.
  std::vector<double> best(n, NAN);
  std::vector<char> moving(n, 0);
  for (int s = 0; s < n; s++) {
    const int a = box.x0 + s * kStripColumns;
    // A mover seen by its outline alone (a figure's thin edges on a plain
    // background) leaves too few moving samples on the cut's rows; on
    // more of them it tells.
    if (strip_costs(RELDISP_CAMERA_LEFT, a, box, k0, k1, row_step) <
            kLeastSamples &&
        (row_step < kLeastResampledStep ||
         strip_costs(RELDISP_CAMERA_LEFT, a, box, k0, k1, sparse_row_step) <
             kLeastSamples))
      continue;
    moving[s] = 1;
    const auto least = std::min_element(costs_.begin(), costs_.end());
    const double d = k0 + static_cast<double>(least - costs_.begin());
    // Not a tie: a texture that repeats fits as well a period away.
    const uint32_t elsewhere = least_cost(k0, d, agreement(d), false);
    if (elsewhere > *least && elsewhere >= kClearlyBetter * *least) best[s] = d;
  }
  // Runs of strips at the disparity of their first one (within the
  // agreement), over at most kRunGap strips in a row that tell nothing.
  for (int s = 0; s < n;) {
    if (std::isnan(best[s])) {
      s++;
      continue;
    }
    const double d = best[s];
    int count = 0, last = s;
    double sum = 0.0;
    for (int t = s; t < n; t++) {
      if (std::isnan(best[t])) {
        if (t - last > kRunGap) break;
        continue;
      }
      if (std::fabs(best[t] - d) > agreement(d)) break;
      count++;
      sum += best[t];
      last = t;
    }
    if (count >= least_strips) {
      int before = s, after = last + 1;
      // Out over strips that move but tell no depth: a still strip is
      // no part of a mover's edge (the floor or the wall there may fit
      // at any depth).
      while (before > 0 && moving[before - 1] && std::isnan(best[before - 1]))
        before--;
      while (after < n && moving[after] && std::isnan(best[after])) after++;
      Run run;
      run.x0 = (box.x0 + s * kStripColumns) * scale_;
      run.x1 = (box.x0 + (last + 1) * kStripColumns) * scale_;
      run.disparity = sum / count * scale_;
      run.strips = count;
      run.outer0 = before == 0 && moving[0]
                       ? g.x0
                       : (box.x0 + before * kStripColumns) * scale_;
      run.outer1 = after == n && moving[n - 1]
                       ? g.x1
                       : (box.x0 + after * kStripColumns) * scale_;
      found.push_back(run);
    }
    s = last + 1;
  }
  return found;
}

}  // namespace reldisp
