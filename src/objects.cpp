// SPDX-License-Identifier: LGPL-2.1-or-later

#include "objects.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <utility>

#include "camera-motion.hpp"

namespace reldisp {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Without timestamps the frames are taken to come at 30 per second.
constexpr double kDefaultFrameSeconds = 1.0 / 30.0;

// The One-Euro filter's speed estimate is itself smoothed at this cutoff.
constexpr double kSpeedCutoffHz = 1.0;

// A track and an object sharing this fraction of the narrower one's columns
// may be the same mover.
constexpr double kMinimumSharedColumns = 0.4;

// Per frame unseen (or of a box that changed size), a track's speeds shrink
// by this factor.
constexpr double kCoastingDamping = 0.7;
// A box is the same size within this fraction.
constexpr double kSameSizeFraction = 0.25;
// An object's disparity may differ from its track's prediction by this
// many px or this fraction.
constexpr double kDisparityGatePixels = 3.0;
constexpr double kDisparityGateFraction = 0.25;

constexpr double kDisparitySpeedGain = 0.2;

// A time offset estimate is used only when it is beyond both (s, and
// standard errors): below them the correction is within the noise.
constexpr double kMinimumAppliedOffset = 1e-3;
constexpr double kOffsetSignificance = 3.0;
// A skew correction less certain than this (px) refuses the pair.
constexpr double kMaximumSkewUncertainty = 1.0;
// The largest skew between two cameras of one frame rate: a frame (s).
constexpr double kPlausibleSkew = 1.0 / 30.0;
// An object's extremities are followed through this many frames unseen.
constexpr int kFollowedThroughMisses = 2;
// A skew below this (s) needs no known speed.
constexpr double kNegligibleSkew = 1e-3;
// The estimator's samples are those whose speed held within what a skew of
// this much (s) would turn into kMaximumSkewUncertainty: steady motion.
constexpr double kEstimatorSkewScale = 0.025;

// A track not seen for this long has left (or stopped moving).
constexpr double kTrackLifetimeSeconds = 2.5;

// A mover does not change depth by more than the disparity gate in a
// frame.  A valid object over most of the columns of a track seen this
// many frames running (and last frame), whose disparity the gate refuses,
// is a misread (an arm at the end of its swing moving in one view only,
// so each view's extremity is another part of the body) or a new mover in
// front: for this frame it is refused rather than reported.  Its new
// track carries on, so a real new mover is reported from the next frame.
constexpr uint32_t kSettledTrackAge = 5;
constexpr double kSameMoverColumns = 0.6;
constexpr double kDoubtfulGateFraction = 0.05;

// How far an unseen track's object may have gone, per second unseen, as a
// fraction of the frame width: a hidden mover comes out elsewhere.
constexpr double kCoastingReach = 0.25;

// Two regions are one object only when they share at least this fraction of
// the shorter one's rows.
constexpr double kMinimumRowOverlap = 0.5;

// ... and are as wide as each other: within this fraction of their disparity
// (the depth extent of a body a third of its distance deep) or this many px,
// and this fraction of their width for the thresholding's differences.
constexpr double kDepthExtent = 0.35;
constexpr double kWidthSlackPixels = 4.0;
constexpr double kWidthSlack = 0.01;
// The most one view's width may differ from the other's, as a fraction of
// the wider one (with kWidthSlackPixels).
constexpr double kLargestWidthChange = 0.5;
// Regions narrower than this (px) are paired only as pieces of a wider
// whole.
constexpr double kNarrowestMatched = 3.0;
// Views exposed apart in time: a walker's sides move at their own speeds
// (a leg swings forward at twice the body's), so its width changes by up to
// this fraction per second (a walker 2 m away: 1.4 widths/s at a stride's
// fastest).
constexpr double kSkewWidthRate = 2.0;

// The most neighbouring regions of one camera taken together as one object.
constexpr int kMaxPieces = 4;
// A match's quality is 1 for a perfect pair and falls with the differences
// in rows and width; each extra piece costs it this much, so that separate
// objects, each matched well, stay separate, while a mover that fell apart
// differently in the two views is taken whole.
constexpr double kPiecePenalty = 0.2;
constexpr double kMinimumQuality = 0.02;
// A candidate this good against the match's quality makes it ambiguous.
constexpr double kAmbiguousQuality = 0.85;

// Two regions whose pictures correlate less than this at the pair's
// disparity are not one thing (a textured figure against its own image
// correlates well above it, even through compression and a softer lens).
constexpr double kMinimumAgreement = 0.3;

// An extremity pair whose pictures at the extremity correlate less than
// this at its disparity, or best more than this many px from it, is not
// one edge seen twice.
constexpr double kMinimumExtremityAgreement = 0.5;
constexpr int kExtremityShiftSlack = 1;
// An object's two extremity pairs agree within this many px or this
// fraction of their disparity (a walker's hands and shoulders stay within
// 8 %); beyond, one of them is another thing's.  Within kPairsSamePixels
// they confirm each other.
constexpr double kPairsAgreePixels = 2.0;
constexpr double kPairsAgreeFraction = 0.08;
constexpr double kPairsSamePixels = 1.0;
// What a pair's evidence is taken to be where the pictures could not be
// compared (too flat, too near a border), and for a pair the pictures do
// not confirm that stands all the same (its partner is no better).
constexpr double kUnknownEvidence = 0.5;
constexpr double kDoubtedEvidence = 0.2;
// The share of the confidence an object keeps with one valid pair of its
// two.
constexpr double kOnePairConfidence = 0.7;

// Two objects are at the same depth when their disparities agree within
// this many px or this fraction.
constexpr double kSameDepthPixels = 1.5;
constexpr double kSameDepthFraction = 0.06;
constexpr double kSameDepthGap = 5.0;

// The running vertical offset: the median of this many recent samples, known
// after kMinimumVerticalSamples.
constexpr size_t kVerticalWindow = 64;
constexpr uint32_t kMinimumVerticalSamples = 8;

// The far movers: a low percentile of the disparities of recent objects,
// known once enough have been seen.
constexpr size_t kFarWindow = 256;
constexpr uint32_t kFarMinimumSamples = 60;
constexpr double kFarPercentile = 0.05;

double smoothing_factor(double cutoff_hz, double dt) {
  const double tau = 1.0 / (2.0 * kPi * cutoff_hz);
  return 1.0 / (1.0 + tau / dt);
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t half = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + half, v.end());
  if (v.size() % 2) return v[half];
  const double upper = v[half];
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + half));
}

// The disparity a pair of regions suggests: from an extremity pair clear of
// the borders where there is one, else from the centres.
double pair_disparity(const ReldispRegion &l, const ReldispRegion &r) {
  if (!l.left_at_border && !r.left_at_border) return l.x0 - r.x0;
  if (!l.right_at_border && !r.right_at_border) return l.x1 - r.x1;
  return 0.5 * ((l.x0 + l.x1) - (r.x0 + r.x1));
}

}  // namespace

double OneEuroFilter::filter(double value, double dt, double time_constant,
                             double beta) {
  if (!initialised_ || !(dt > 0.0)) {
    initialised_ = true;
    value_ = value;
    speed_ = 0.0;
    return value_;
  }
  const double predicted = value_ + speed_ * dt;
  const double raw_speed = (value - value_) / dt;
  speed_ += smoothing_factor(kSpeedCutoffHz, dt) * (raw_speed - speed_);
  const double cutoff =
      1.0 / (2.0 * kPi * time_constant) + beta * std::fabs(speed_);
  value_ = predicted + smoothing_factor(cutoff, dt) * (value - predicted);
  return value_;
}

namespace {

// The union of regions [first, first + n) of one camera: one object seen in
// pieces.
ReldispRegion union_of(const ReldispRegion *regions, int first, int n) {
  return region_union(regions + first, static_cast<size_t>(n));
}

// Whether what a border cuts off in one view can be one thing with what
// the other view shows whole.  In front of parallel cameras a mover lies
// further right in the left view, so a view that cuts it off at the
// border the other camera sees past (the left view's right border, the
// right view's left one) shows no more of it than the other view (within
// allowed px).  The other way round nothing is asked: beyond its outer
// border a view sees what the other camera cannot, and a region there may
// hold more than the mover.
bool clipped_views_agree(const ReldispRegion &l, const ReldispRegion &r,
                         double allowed) {
  const double lw = l.x1 - l.x0, rw = r.x1 - r.x0;
  const bool left_cut = l.right_at_border && !r.right_at_border &&
                        !l.left_at_border && !r.left_at_border;
  const bool right_cut = r.left_at_border && !l.left_at_border &&
                         !l.right_at_border && !r.right_at_border;
  if ((left_cut && rw < lw - allowed) || (right_cut && lw < rw - allowed))
    return false;
  return true;
}

// The quality of a match, in (0, 1], or 0 when the two cannot be one object.
double pair_gain(const ReldispParams &params, double max_disparity,
                 const ReldispRegion &l, const ReldispRegion &r,
                 const StereoViews *views, double skew) {
  const double ry0 = r.y0 + params.vertical_offset;
  const double ry1 = r.y1 + params.vertical_offset;
  const double lh = l.y1 - l.y0, rh = r.y1 - r.y0;
  const double shorter = std::max(1.0, std::min(lh, rh));
  const double overlap = std::min(l.y1, ry1) - std::max(l.y0, ry0);
  if (overlap < kMinimumRowOverlap * shorter) return 0.0;
  const double d = pair_disparity(l, r) + params.disparity_offset;
  if (d < params.min_disparity || d > max_disparity) return 0.0;
  double cost = (std::fabs(l.y0 - ry0) + std::fabs(l.y1 - ry1)) / shorter;
  const bool clipped = l.left_at_border || l.right_at_border ||
                       r.left_at_border || r.right_at_border;
  // The same thing is about as wide in both views: its left-most and
  // right-most disparities differ only by its depth extent, a fraction of
  // its distance and so of its disparity.
  const double lw = l.x1 - l.x0, rw = r.x1 - r.x0;
  // A sliver (an edge moving less than a pixel) has no shape to tell its
  // partner by: any other sliver on its rows fits it as well.
  if (!clipped && std::min(lw, rw) < kNarrowestMatched) return 0.0;
  const double wider = std::max(1.0, std::max(lw, rw));
  // Never more than a fraction of the object's own width: a speck 20 px
  // wide is not 20 px deeper on one side.
  const double allowed =
      std::min(std::max(kWidthSlackPixels, kDepthExtent * std::fabs(d)) +
                   (kWidthSlack + kSkewWidthRate * skew) * wider,
               kWidthSlackPixels + kLargestWidthChange * wider);
  if (!clipped) {
    const double difference = std::fabs(lw - rw);
    if (difference > allowed) return 0.0;
    cost += difference / allowed;
  } else if (!clipped_views_agree(l, r, allowed)) {
    return 0.0;
  }
  double quality = 1.0 - 0.5 * std::min(cost, 1.5);
  // The pictures, where the pair says where to compare them: at an
  // extremity pair clear of the borders, on the rows the boxes give.
  const bool placed = (!l.left_at_border && !r.left_at_border) ||
                      (!l.right_at_border && !r.right_at_border);
  if (views && placed) {
    const bool rows_placed = !l.top_at_border && !r.top_at_border &&
                             !l.bottom_at_border && !r.bottom_at_border;
    const double dy = rows_placed ? 0.5 * ((l.y0 - r.y0) + (l.y1 - r.y1))
                                  : params.vertical_offset;
    const Agreement agreement =
        patch_agreement(*views, l, pair_disparity(l, r), dy);
    if (std::isfinite(agreement.correlation)) {
      // Pictures that do not correlate near the pair's disparity are not
      // the same thing seen twice.
      if (agreement.correlation < kMinimumAgreement) return 0.0;
      quality *= 0.5 + 0.5 * agreement.correlation;
    }
  }
  return quality;
}

// The disparity of a pair of regions from its extremity pairs clear of
// the borders; false when both are at a border.
bool clear_disparity(const ReldispRegion &l, const ReldispRegion &r,
                     double &d) {
  double sum = 0.0;
  int n = 0;
  if (!l.left_at_border && !r.left_at_border) {
    sum += l.x0 - r.x0;
    n++;
  }
  if (!l.right_at_border && !r.right_at_border) {
    sum += l.x1 - r.x1;
    n++;
  }
  d = n ? sum / n : 0.0;
  return n > 0;
}

bool match_disparity(const RegionMatch &m, double &d) {
  return clear_disparity(m.left, m.right, d);
}

// Neighbouring objects at the same depth, sharing rows and close beside
// each other, are the pieces of one mover (two swinging arms beside a still
// torso): one object.
void merge_same_depth(const ReldispParams &params, const ReldispRegion *left,
                      const ReldispRegion *right,
                      std::vector<RegionMatch> &matches) {
  for (size_t k = 0; k + 1 < matches.size();) {
    const RegionMatch &a = matches[k], &b = matches[k + 1];
    double da = 0.0, db = 0.0;
    const bool measured = match_disparity(a, da) && match_disparity(b, db);
    const double wa = a.left.x1 - a.left.x0, wb = b.left.x1 - b.left.x0;
    const double shorter =
        std::max(1.0, std::min(a.left.y1 - a.left.y0, b.left.y1 - b.left.y0));
    const double overlap =
        std::min(a.left.y1, b.left.y1) - std::max(a.left.y0, b.left.y0);
    const double gap = b.left.x0 - a.left.x1;
    const bool same_depth =
        measured &&
        std::fabs(da - db) <=
            std::max(kSameDepthPixels, kSameDepthFraction * std::max(da, db));
    // Beside each other: within the larger's width, or within a gap that
    // scales with the distance as their sizes do (a few times their
    // disparity, half a metre for cameras 8 cm apart).
    const double allowed_gap =
        std::max({static_cast<double>(params.merge_distance), wa, wb,
                  kSameDepthGap * std::max(da, db)});
    const bool beside =
        overlap >= kMinimumRowOverlap * shorter && gap <= allowed_gap;
    if (!same_depth || !beside) {
      k++;
      continue;
    }
    RegionMatch m;
    m.left_first = a.left_first;
    m.left_count = b.left_first + b.left_count - a.left_first;
    m.right_first = a.right_first;
    m.right_count = b.right_first + b.right_count - a.right_first;
    m.left = union_of(left, m.left_first, m.left_count);
    m.right = union_of(right, m.right_first, m.right_count);
    m.quality = std::min(a.quality, b.quality);
    matches[k] = m;
    matches.erase(matches.begin() + static_cast<ptrdiff_t>(k) + 1);
  }
}

// A region that a match takes alone, while a region of the other camera
// that no match took would pair with it nearly as well at another
// disparity, is ambiguous (one bar of two alike, a sliver of an edge): the
// match is refused, not guessed.  A region that another match took is no
// alternative: the order of the views decided between them.
void refuse_ambiguous(const ReldispRegion *left, int n_left,
                      const ReldispRegion *right, int n_right,
                      const std::vector<double> &single,
                      std::vector<RegionMatch> &matches) {
  std::vector<bool> taken[2] = {std::vector<bool>(n_left, false),
                                std::vector<bool>(n_right, false)};
  for (const RegionMatch &m : matches) {
    for (int i = 0; i < m.left_count; i++) taken[0][m.left_first + i] = true;
    for (int j = 0; j < m.right_count; j++) taken[1][m.right_first + j] = true;
  }
  // Whether region i of the left view (from_left) or of the right view,
  // matched at disparity d with quality, has a free alternative.
  auto has_alternative = [&](bool from_left, int i, double d, double quality) {
    const int n_other = from_left ? n_right : n_left;
    for (int k = 0; k < n_other; k++) {
      if (taken[from_left ? 1 : 0][k]) continue;
      const int l = from_left ? i : k, r = from_left ? k : i;
      const double q = single[static_cast<size_t>(l) * n_right + r];
      if (q <= 0.0 || q < kAmbiguousQuality * quality) continue;
      double other_d = 0.0;
      if (clear_disparity(left[l], right[r], other_d) &&
          too_far_apart(d, other_d))
        return true;
    }
    return false;
  };
  auto ambiguous = [&](const RegionMatch &m) {
    double d = 0.0;
    if (!match_disparity(m, d)) return false;
    return (m.left_count == 1 &&
            has_alternative(true, m.left_first, d, m.quality)) ||
           (m.right_count == 1 &&
            has_alternative(false, m.right_first, d, m.quality));
  };
  matches.erase(std::remove_if(matches.begin(), matches.end(), ambiguous),
                matches.end());
}

}  // namespace

std::vector<RegionMatch> match_regions(const ReldispParams &params, int width,
                                       const ReldispRegion *left, int n_left,
                                       const ReldispRegion *right, int n_right,
                                       const StereoViews *views, double skew) {
  const double max_disparity = largest_disparity(params, width);
  // An order-preserving assignment of most gain (quality times the motion
  // it explains), as in aligning two sequences; a step may take up to
  // kMaxPieces neighbouring regions of either camera as one object, because one
  // mover can fall apart into pieces differently in the two views.  Each piece
  // matched alone counts more than the pieces together, so separate objects
  // stay separate.
  const int stride = n_right + 1;
  std::vector<double> best(static_cast<size_t>(n_left + 1) * stride, 0.0);
  struct Step {
    int a, b;  // pieces taken from left and right; 0 = a region skipped
  };
  std::vector<Step> step(best.size(), {0, 0});
  std::vector<double> step_quality(best.size(), 0.0);
  // Each single region's quality against each single one of the other
  // camera: the candidates a match is held against.
  std::vector<double> single(static_cast<size_t>(n_left) * n_right, 0.0);
  for (int i = 0; i <= n_left; i++)
    for (int j = 0; j <= n_right; j++) {
      if (i == 0 && j == 0) continue;
      double &here = best[static_cast<size_t>(i) * stride + j];
      Step &how = step[static_cast<size_t>(i) * stride + j];
      here = -1.0;
      if (i > 0 && best[static_cast<size_t>(i - 1) * stride + j] > here) {
        here = best[static_cast<size_t>(i - 1) * stride + j];
        how = {1, 0};
      }
      if (j > 0 && best[static_cast<size_t>(i) * stride + j - 1] > here) {
        here = best[static_cast<size_t>(i) * stride + j - 1];
        how = {0, 1};
      }
      for (int a = 1; a <= std::min(i, kMaxPieces); a++)
        for (int b = 1; b <= std::min(j, kMaxPieces); b++) {
          const ReldispRegion l = union_of(left, i - a, a);
          const ReldispRegion r = union_of(right, j - b, b);
          const double quality =
              pair_gain(params, max_disparity, l, r, views, skew);
          if (a == 1 && b == 1)
            single[static_cast<size_t>(i - 1) * n_right + j - 1] = quality;
          if (quality <= 0.0) continue;
          // Weighed by how much motion the match explains.
          const double g =
              std::max(kMinimumQuality, quality - kPiecePenalty * (a + b - 2)) *
              (static_cast<double>(l.moving_pixels) + r.moving_pixels);
          const double total =
              best[static_cast<size_t>(i - a) * stride + j - b] + g;
          if (total > here) {
            here = total;
            how = {a, b};
            step_quality[static_cast<size_t>(i) * stride + j] = quality;
          }
        }
    }
  std::vector<RegionMatch> matches;
  for (int i = n_left, j = n_right; i > 0 || j > 0;) {
    const Step how = step[static_cast<size_t>(i) * stride + j];
    if (how.a > 0 && how.b > 0) {
      RegionMatch m;
      m.left_first = i - how.a;
      m.left_count = how.a;
      m.right_first = j - how.b;
      m.right_count = how.b;
      m.left = union_of(left, m.left_first, m.left_count);
      m.right = union_of(right, m.right_first, m.right_count);
      m.quality = step_quality[static_cast<size_t>(i) * stride + j];
      matches.push_back(m);
    }
    i -= how.a > 0 ? how.a : 0;
    j -= how.b > 0 ? how.b : 0;
    if (how.a == 0 && how.b == 0) break;
  }
  std::reverse(matches.begin(), matches.end());
  refuse_ambiguous(left, n_left, right, n_right, single, matches);
  merge_same_depth(params, left, right, matches);
  return matches;
}

void ObjectTracker::reset() {
  // The alignment estimates describe the cameras, not the frames: kept.
  tracks_.clear();
  have_time_ = false;
}

void ObjectTracker::refresh_far_movers(const ReldispObject *objects,
                                       uint32_t n_objects,
                                       ReldispAlignment &alignment) {
  far_disparities_.resize(kFarWindow);
  for (uint32_t k = 0; k < n_objects; k++) {
    if (!objects[k].valid) continue;
    far_disparities_[far_next_] = objects[k].raw_disparity;
    far_next_ = (far_next_ + 1) % kFarWindow;
    far_samples_++;
  }
  const size_t held = std::min<size_t>(far_samples_, kFarWindow);
  alignment.far_samples = far_samples_;
  alignment.far_known = far_samples_ >= kFarMinimumSamples;
  if (!held) {
    alignment.far_disparity = 0.0;
    return;
  }
  std::vector<double> v(
      far_disparities_.begin(),
      far_disparities_.begin() + static_cast<ptrdiff_t>(held));
  const size_t at = static_cast<size_t>(kFarPercentile * (held - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<ptrdiff_t>(at), v.end());
  alignment.far_disparity = v[at];
}

double ObjectTracker::time_offset(const ReldispParams &params) const {
  const TimeOffsetEstimator::Estimate e = time_offset_.estimate();
  // An estimate within its uncertainty of zero (or under a millisecond)
  // changes nothing that matters: synchronised cameras stay as they are.
  if (params.estimate_time_offset && e.known &&
      std::fabs(e.offset) > std::max(kMinimumAppliedOffset,
                                     kOffsetSignificance * e.standard_error))
    return e.offset;
  return params.time_offset_ns * 1e-9;
}

bool too_far_apart(double a, double b) {
  return std::fabs(a - b) >
         std::max(kPairsAgreePixels,
                  kPairsAgreeFraction * std::max(std::fabs(a), std::fabs(b)));
}

double largest_disparity(const ReldispParams &params, int width) {
  return params.max_disparity > 0.0 ? params.max_disparity : width * 0.5;
}

void measure_pairs(const ReldispParams &params, int width, ReldispObject &o) {
  double sum = 0.0;
  int pairs = 0;
  if (o.leftmost_valid) {
    sum += o.leftmost_disparity;
    pairs++;
  }
  if (o.rightmost_valid) {
    sum += o.rightmost_disparity;
    pairs++;
  }
  o.valid = pairs > 0;
  o.disparity = o.raw_disparity = pairs ? sum / pairs : 0.0;
  o.has_distance = reldisp_distance_from_disparity(
      &params, width, o.disparity, &o.relative_distance, &o.distance);
}

double confirm_extremity_pairs(const ReldispParams &params, int width,
                               const StereoViews *views, ReldispObject &o) {
  const ReldispCameraMotion &l = o.left, &r = o.right;
  int *valid[2] = {&o.leftmost_valid, &o.rightmost_valid};
  const double disparity[2] = {o.leftmost_disparity, o.rightmost_disparity};
  const bool both = o.leftmost_valid && o.rightmost_valid;
  const double apart = std::fabs(disparity[0] - disparity[1]);
  // Two pairs that agree to a pixel confirm each other.
  if (both && apart <= kPairsSamePixels) return 1.0;
  // Within what one mover's depth and its edges' thresholding give, they
  // stand unless the pictures refute one and confirm the other.
  const bool far_apart = too_far_apart(disparity[0], disparity[1]);
  const bool rows_placed = (!l.top_at_border && !r.top_at_border) ||
                           (!l.bottom_at_border && !r.bottom_at_border);
  const double dy = rows_placed ? o.vertical_offset : params.vertical_offset;
  const double left_x[2] = {l.x0, l.x1}, right_x[2] = {r.x0, r.x1};
  // Each pair left alone, or the two that disagree: the pictures at each
  // extremity say which is one edge seen twice.
  bool agrees[2] = {false, false}, refuted[2] = {false, false};
  double evidence[2] = {kUnknownEvidence, kUnknownEvidence};
  for (int k = 0; k < 2 && views; k++) {
    if (!*valid[k]) continue;
    const Agreement a =
        extremity_agreement(*views, k, left_x[k], right_x[k], l.y0, l.y1, dy);
    if (!std::isfinite(a.correlation)) continue;
    agrees[k] = a.correlation >= kMinimumExtremityAgreement &&
                std::abs(a.shift) <= kExtremityShiftSlack;
    refuted[k] = !agrees[k];
    evidence[k] = agrees[k] ? a.correlation : kDoubtedEvidence;
  }
  if (views && both && far_apart) {
    // Pairs too far apart for one mover (or seen apart in time): those the
    // pictures confirm; with neither confirmed, neither (ambiguous, not
    // guessed).
    o.leftmost_valid = agrees[0];
    o.rightmost_valid = agrees[1];
  } else if (both) {
    for (int k = 0; k < 2; k++)
      if (refuted[k] && agrees[1 - k]) *valid[k] = 0;
  } else {
    // One pair alone, the other side cut by a border: where the cut is at
    // an outer edge (the left view's left, the right view's right, beyond
    // which the other camera does not see) the pair stands only where the
    // pictures confirm it; the other camera may not see that thing at all.
    const bool cut_outside = l.left_at_border || r.right_at_border;
    for (int k = 0; k < 2; k++)
      if (refuted[k] || (views && cut_outside && !agrees[k])) *valid[k] = 0;
  }
  measure_pairs(params, width, o);
  double sum = 0.0;
  int kept = 0;
  for (int k = 0; k < 2; k++)
    if (*valid[k]) {
      sum += evidence[k];
      kept++;
    }
  return kept ? sum / kept : 0.0;
}

double confidence_of(const ReldispObject &o, double evidence) {
  if (!o.valid) return 0.0;
  const bool both = o.leftmost_valid && o.rightmost_valid;
  return std::clamp(evidence, 0.0, 1.0) * (both ? 1.0 : kOnePairConfidence);
}

double ObjectTracker::follow_edges(EdgeMotion &e,
                                   const ReldispCameraMotion &box, double time,
                                   bool continuous, double skew) {
  const double dt = time - e.time;
  continuous = continuous && e.seen && dt > 0.0;
  const double width = box.x1 - box.x0;
  const bool same_size =
      e.seen && std::fabs(width - e.width) <=
                    kSameSizeFraction * std::max(width, e.width);
  double uncertain;  // px: how far a correction by this speed may be off
  if (continuous && e.has_speed) {
    const double now0 = (box.x0 - e.x0) / dt, now1 = (box.x1 - e.x1) / dt;
    // Where the box changed size (a limb started or stopped moving at one
    // side) the side whose speed held is the object's.
    const double now = same_size ? 0.5 * (now0 + now1)
                       : std::fabs(now0 - e.speed) <= std::fabs(now1 - e.speed)
                           ? now0
                           : now1;
    // Smoothed over two frames; the correction is trusted only while the
    // frame's own speed stays near it (not at a turn).
    e.previous_change = e.change;
    e.change = std::fabs(now - e.speed);
    e.speed = 0.5 * (e.speed + now);
    uncertain = std::max(e.change, 0.5 * e.previous_change) * std::fabs(skew);
    // Each side's speed over the last frame alone: moving an extremity by
    // it over a skew shorter than the frame interpolates between its last
    // two positions.  Where the box changed size one side jumped.
    const double now_sides[2] = {now0, now1};
    for (int k = 0; k < 2; k++) {
      e.side_change[k] =
          std::fabs(now_sides[k] - (e.has_side_speeds ? e.side_speed[k] : 0.0));
      e.side_speed[k] = now_sides[k];
    }
    e.has_side_speeds = same_size;
  } else if (continuous && same_size) {
    e.side_speed[0] = (box.x0 - e.x0) / dt;
    e.side_speed[1] = (box.x1 - e.x1) / dt;
    // A first speed: as uncertain as it is large.
    for (int k = 0; k < 2; k++) e.side_change[k] = std::fabs(e.side_speed[k]);
    e.has_side_speeds = true;
    e.speed = 0.5 * (e.side_speed[0] + e.side_speed[1]);
    e.change = e.previous_change = std::fabs(e.speed);
    e.has_speed = true;
    uncertain = e.change * std::fabs(skew);
  } else {
    // Not followed: its speed is not known at all.
    e.has_speed = false;
    e.has_side_speeds = false;
    e.change = e.previous_change = 0.0;
    uncertain = std::fabs(skew) > kNegligibleSkew
                    ? std::numeric_limits<double>::infinity()
                    : 0.0;
  }
  e.x0 = box.x0;
  e.x1 = box.x1;
  e.width = width;
  e.interval = continuous ? dt : 0.0;
  e.time = time;
  e.seen = true;
  return uncertain;
}

void ObjectTracker::correct_sides(const EdgeMotion &moved,
                                  const EdgeMotion &other,
                                  const double (&skews)[2], ReldispObject &o) {
  double *disparities[2] = {&o.leftmost_disparity, &o.rightmost_disparity};
  int *valid[2] = {&o.leftmost_valid, &o.rightmost_valid};
  for (int k = 0; k < 2; k++) {
    if (!*valid[k]) continue;
    const double v = moved.side_speed[k];
    // The union of a difference keeps, on each side, the frame whose
    // extremity reaches further out: the reference's where that side
    // moves inwards (the left side moving right), else the current one's.
    const bool from_reference = (k == 0) == (v >= 0.0);
    const double skew = skews[from_reference ? 1 : 0];
    // How far the correction may be off: a side accelerating by its
    // change over the interval bends its path by about this much between
    // the two positions interpolated; and the earlier view saw the same
    // side move at its own speed, a skew before (a turn between the two
    // views' instants shows only there).
    const double dt = moved.interval;
    double uncertain = std::numeric_limits<double>::infinity();
    if (dt > 0.0 && other.has_side_speeds)
      uncertain =
          std::max(moved.side_change[k] *
                       std::fabs(skew * (dt - std::fabs(skew))) / (2.0 * dt),
                   std::fabs(other.side_speed[k] - v) * std::fabs(skew));
    if (std::fabs(skew) > kNegligibleSkew &&
        uncertain > kMaximumSkewUncertainty) {
      *valid[k] = 0;
      continue;
    }
    // Exposed skew later, the side had moved on by v * skew, which reads
    // as that much less disparity.
    *disparities[k] += v * skew;
  }
}

void ObjectTracker::skews(const ReldispParams &params,
                          const ExposureTimes &times, double (&out)[2]) const {
  const double offset = time_offset(params);
  out[0] = times.current[1] - times.current[0] + offset;
  out[1] = times.reference[1] - times.reference[0] + offset;
}

int64_t ObjectTracker::update(const ReldispParams &params, int width,
                              int64_t timestamp, const ExposureTimes &times,
                              ReldispObject *objects, const bool *doubtful,
                              uint32_t n_objects, ReldispAlignment &alignment) {
  // By the timestamps alone, and as used.
  const double stamped[2] = {times.current[1] - times.current[0],
                             times.reference[1] - times.reference[0]};
  double skews[2];
  this->skews(params, times, skews);
  const double stamped_mean = 0.5 * (stamped[0] + stamped[1]);
  const double skew = 0.5 * (skews[0] + skews[1]);
  const double largest_skew =
      std::max(std::fabs(skews[0]), std::fabs(skews[1]));
  double dt = kDefaultFrameSeconds;
  if (timestamp >= 0 && have_time_ && timestamp > last_time_)
    dt = (timestamp - last_time_) * 1e-9;
  have_time_ = timestamp >= 0;
  last_time_ = timestamp;

  // Every track moved on by its speed; where each object is.
  struct Measure {
    double x, y, w, h, d;
  };
  std::vector<Measure> measures(n_objects);
  for (uint32_t k = 0; k < n_objects; k++) {
    const ReldispObject &o = objects[k];
    Measure &m = measures[k];
    m.x = 0.5 * (o.left.x0 + o.left.x1);
    m.y = 0.5 * (o.left.y0 + o.left.y1);
    m.w = o.left.x1 - o.left.x0;
    m.h = o.left.y1 - o.left.y0;
    m.d = o.valid ? o.raw_disparity
                  : 0.5 * ((o.left.x0 + o.left.x1) - (o.right.x0 + o.right.x1));
  }
  for (Track &t : tracks_) {
    t.x += t.vx * dt;
    t.y += t.vy * dt;
    if (t.has_disparity) t.disparity += t.disparity_speed * dt;
    if (t.missed > 0) {
      // Unseen, a track slows down rather than flying off on a speed that
      // may have come from a piece of it starting or stopping.
      t.vx *= kCoastingDamping;
      t.vy *= kCoastingDamping;
      t.disparity_speed *= kCoastingDamping;
    }
  }

  struct Candidate {
    double cost;
    size_t track;
    uint32_t object;
  };
  std::vector<Candidate> candidates;
  // Per object, a settled track over its columns whose disparity gate
  // refused it, or -1.
  std::vector<int> jumped_from(n_objects, -1);
  for (size_t i = 0; i < tracks_.size(); i++) {
    const Track &t = tracks_[i];
    for (uint32_t k = 0; k < n_objects; k++) {
      const Measure &m = measures[k];
      // Near enough, or sharing enough columns: one mover's box changes
      // size when its pieces start and stop moving.
      const double unseen = t.missed * dt;
      const double gate_x = std::max(24.0, 0.6 * std::max(m.w, t.width)) +
                            kCoastingReach * width * unseen;
      const double dx = std::fabs(m.x - t.x);
      const double shared = std::min(m.x + m.w / 2, t.x + t.width / 2) -
                            std::max(m.x - m.w / 2, t.x - t.width / 2);
      const double shared_fraction =
          shared / std::max(1.0, std::min(m.w, t.width));
      if (dx > gate_x && shared_fraction < kMinimumSharedColumns) continue;
      // The best match shares most of both boxes, so that a sliver of a
      // mover does not take its id from the rest of it.
      double cost =
          1.0 - std::max(0.0, shared) / std::max(1.0, std::max(m.w, t.width));
      if (t.has_disparity) {
        // The track's disparity is brought to the left camera's instant;
        // the measurement is not yet.
        const EdgeMotion &e = t.edges[skew >= 0.0 ? 1 : 0];
        const double md = m.d + (e.has_speed ? e.speed : t.vx) * skew;
        // Free-running cameras whose offset is not known yet: a change of
        // speed (a turn) changes the disparity by the change times the
        // skew, up to a frame's worth, as much as the box moved against
        // the prediction.
        const double turn =
            std::fabs(m.x - t.x) * std::min(1.0, kPlausibleSkew / dt);
        const double gate_d =
            std::max(kDisparityGatePixels,
                     kDisparityGateFraction *
                         std::max(std::fabs(md), std::fabs(t.disparity))) +
            turn;
        const double dd = std::fabs(md - t.disparity);
        const bool settled = t.age >= kSettledTrackAge && t.missed == 0;
        const double doubt_gate =
            std::max(kDisparityGatePixels,
                     kDoubtfulGateFraction * std::fabs(t.disparity)) +
            turn;
        if (settled && doubtful[k] && objects[k].valid && dd > doubt_gate &&
            shared >= kSameMoverColumns * std::max(m.w, t.width))
          jumped_from[k] = static_cast<int>(i);
        if (dd > gate_d) {
          if (settled && objects[k].valid &&
              shared >= kSameMoverColumns * std::max(m.w, t.width))
            jumped_from[k] = static_cast<int>(i);
          continue;
        }
        cost += dd / gate_d;
      }
      cost += 0.5 * std::fabs(m.h - t.height) /
              std::max(1.0, std::max(m.h, t.height));
      // Between equals, the longer-lived track keeps its object.
      cost -= 0.1 * std::min(t.age, 30u) / 30.0;
      candidates.push_back({cost, i, k});
    }
  }
  std::sort(
      candidates.begin(), candidates.end(),
      [](const Candidate &a, const Candidate &b) { return a.cost < b.cost; });
  std::vector<int> track_of(n_objects, -1);
  std::vector<bool> track_taken(tracks_.size(), false);
  for (const Candidate &c : candidates) {
    if (track_taken[c.track] || track_of[c.object] >= 0) continue;
    track_taken[c.track] = true;
    track_of[c.object] = static_cast<int>(c.track);
  }
  // An object that jumped off the settled track it took, or that no other
  // object took, is refused.
  for (uint32_t k = 0; k < n_objects; k++) {
    const int from = jumped_from[k];
    if (from < 0 || (track_of[k] != from && track_taken[from])) continue;
    ReldispObject &o = objects[k];
    o.valid = o.leftmost_valid = o.rightmost_valid = 0;
    measure_pairs(params, width, o);
  }

  for (size_t i = 0; i < tracks_.size(); i++)
    if (!track_taken[i]) tracks_[i].missed++;
  for (uint32_t k = 0; k < n_objects; k++) {
    if (track_of[k] >= 0) continue;
    Track t{};
    t.id = next_id_++;
    if (next_id_ == 0) next_id_ = 1;
    t.x = measures[k].x;
    t.y = measures[k].y;
    t.width = measures[k].w;
    t.height = measures[k].h;
    track_of[k] = static_cast<int>(tracks_.size());
    tracks_.push_back(t);
  }

  for (uint32_t k = 0; k < n_objects; k++) {
    Track &t = tracks_[track_of[k]];
    ReldispObject &o = objects[k];
    const Measure &m = measures[k];
    // The time since this track was last seen: its speed spans it.
    const double seen_dt = dt * (t.missed + 1);
    const bool same_size =
        std::fabs(m.w - t.width) <= kSameSizeFraction * std::max(m.w, t.width);
    if (t.age > 0 && t.missed == 0 && same_size) {
      // The prediction moved t.x on by a frame of the old speed; the new
      // speed is what the measurement says about it.  A box that changed
      // size (a piece started or stopped moving) says nothing about it.
      const double x_before = t.x - t.vx * seen_dt;
      const double y_before = t.y - t.vy * seen_dt;
      t.vx = 0.5 * t.vx + 0.5 * (m.x - x_before) / seen_dt;
      t.vy = 0.5 * t.vy + 0.5 * (m.y - y_before) / seen_dt;
    } else if (!same_size) {
      t.vx *= kCoastingDamping;
      t.vy *= kCoastingDamping;
    }
    t.x = m.x;
    t.y = m.y;
    t.width = m.w;
    t.height = m.h;
    // Each view's extremities followed over the last frame; the pair is
    // brought to one instant by the speed of the view that exposed later,
    // moved back in time by the skew: its own recent motion (a turn it has
    // begun included), not a prediction from the other view.
    // Followed through a frame or two unseen (a frame where the cameras'
    // regions did not pair), over the time since.
    const bool continuous = t.age > 0 && t.missed <= kFollowedThroughMisses;
    double uncertainties[2];
    for (int c = 0; c < 2; c++)
      uncertainties[c] =
          follow_edges(t.edges[c], c == 0 ? o.left : o.right, times.current[c],
                       continuous, largest_skew);
    const int later = skew >= 0.0 ? 1 : 0;
    const EdgeMotion &moved = t.edges[later];
    // Where the mean speed held, it tells the offset too (the estimator's
    // samples), from objects measured on both sides: a one-sided object's
    // disparity is one side's, and which side changes from frame to frame
    // (one mover of two side by side, a side refused), which no offset
    // explains.
    const bool steady = uncertainties[later] <= kMaximumSkewUncertainty;
    const EdgeMotion &left = t.edges[0];
    const bool both_sides = o.leftmost_valid && o.rightmost_valid;
    if (o.valid && both_sides && steady && moved.has_speed && left.has_speed &&
        std::max(left.change, left.previous_change) * kEstimatorSkewScale <
            kMaximumSkewUncertainty)
      time_offset_.add(t.id, left.speed, o.raw_disparity, stamped_mean);
    if (o.valid && moved.has_side_speeds &&
        (skews[0] != 0.0 || skews[1] != 0.0)) {
      correct_sides(moved, t.edges[1 - later], skews, o);
    } else if (o.valid && (!steady || !moved.has_speed) &&
               largest_skew > kNegligibleSkew) {
      // Where the correction is not known to a pixel (a turn, a track
      // just begun, a box that changed size), the pair is refused rather
      // than guessed.
      o.valid = o.leftmost_valid = o.rightmost_valid = 0;
    } else if (o.valid && moved.has_speed &&
               (skews[0] != 0.0 || skews[1] != 0.0)) {
      // A box that changed size: both sides by the mean speed, the
      // leading extremity from the current frames, the trailing one from
      // the references.
      const double v = moved.speed;
      o.leftmost_disparity += v * (v >= 0.0 ? skews[1] : skews[0]);
      o.rightmost_disparity += v * (v >= 0.0 ? skews[0] : skews[1]);
    }
    measure_pairs(params, width, o);
    if (o.valid) {
      if (t.has_disparity) {
        // An outlier (one extremity off for a frame) moves the track's
        // disparity a little and its speed not at all.
        const double innovation = o.raw_disparity - t.disparity;
        const double gate =
            std::max(kDisparityGatePixels,
                     kDisparityGateFraction * std::fabs(t.disparity));
        const bool outlier = std::fabs(innovation) > 0.5 * gate;
        if (!outlier && t.missed == 0)
          t.disparity_speed += kDisparitySpeedGain * (innovation / seen_dt);
        t.disparity += (outlier ? 0.2 : 0.6) * innovation;
      } else {
        t.disparity = o.raw_disparity;
      }
      t.has_disparity = true;
      if (params.smoothing > 0.0) {
        o.disparity = t.smoother.filter(
            o.raw_disparity, seen_dt, params.smoothing, params.smoothing_beta);
        o.smoothed = 1;
        reldisp_distance_from_disparity(&params, width, o.disparity,
                                        &o.relative_distance, &o.distance);
      }
    }
    t.missed = 0;
    t.age++;
    o.id = t.id;
    o.age = t.age;
  }

  // Tracks gone for too long leave.
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [dt](const Track &t) {
                                 return t.missed * dt > kTrackLifetimeSeconds;
                               }),
                tracks_.end());

  // The vertical offset from every paired object's edges clear of a
  // border, valid or not: an offset beyond vertical_tolerance makes every
  // object invalid, and that is when the estimate is needed.
  vertical_offsets_.resize(kVerticalWindow);
  for (uint32_t k = 0; k < n_objects; k++) {
    const ReldispObject &o = objects[k];
    if (o.left.brightness_change || o.right.brightness_change) continue;
    const ReldispCameraMotion &l = o.left, &r = o.right;
    auto add = [this](double v) {
      vertical_offsets_[vertical_next_] = v;
      vertical_next_ = (vertical_next_ + 1) % kVerticalWindow;
      vertical_samples_++;
    };
    if (!l.top_at_border && !r.top_at_border) add(l.y0 - r.y0);
    if (!l.bottom_at_border && !r.bottom_at_border) add(l.y1 - r.y1);
  }
  const size_t held = std::min<size_t>(vertical_samples_, kVerticalWindow);
  alignment.vertical_offset_samples = vertical_samples_;
  alignment.vertical_offset_known =
      vertical_samples_ >= kMinimumVerticalSamples;
  alignment.vertical_offset = median_of(std::vector<double>(
      vertical_offsets_.begin(),
      vertical_offsets_.begin() + static_cast<ptrdiff_t>(held)));
  refresh_far_movers(objects, n_objects, alignment);
  time_offset_.refit();
  const TimeOffsetEstimator::Estimate e = time_offset_.estimate();
  alignment.time_offset_known = e.known;
  alignment.time_offset_estimate_ns = std::llround(e.offset * 1e9);
  alignment.time_offset_samples = e.samples;
  return std::llround(skews[0] * 1e9);
}

}  // namespace reldisp
