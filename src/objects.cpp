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

// A box's top and bottom offsets between the views agree within this many
// rows when both are one edge's (the threshold moves each by a pixel).
constexpr double kSameEdgesPixels = 2.0;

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
// ... unless one of them moves in less than this fraction of its box: the
// box shows mostly what does not move (the wall behind an arm swung across
// it, a walker's still parts between its moving ones), and its pictures
// need not fit at the mover's depth.  Such a match keeps half its quality.
constexpr double kSparseMotion = 0.3;
constexpr double kSparseQuality = 0.5;

// An extremity pair whose pictures at the extremity correlate less than
// this at its disparity, or best more than this many px from it, is not
// one edge seen twice.
constexpr double kMinimumExtremityAgreement = 0.5;
constexpr int kExtremityShiftSlack = 1;
// Regions whose widths differ more than one mover's would are matched only
// where the pictures at an extremity agree at least this well (at both, or
// at the near mover's edge alone), and such a match has at most this
// quality.  A mover too narrow for edges of its own needs as much at one of
// its ends.
constexpr double kConfirmedEdgeAgreement = 0.65;
constexpr double kSideBySideQuality = 0.5;
// Two pairs that the pictures fit well beyond the slack, at shifts within
// this many px of each other, are one view's edges misplaced together.
constexpr int kSameShiftSlack = 1;
// An object's two extremity pairs within this many px confirm each other.
// They agree within that or this fraction of their disparity (a walker's
// hands and shoulders stay within 8 %); beyond, one of them is another
// thing's.  With a floor of 2 px, two figures at close depths (7-9 px)
// were one object at their mean (the crowd at noise 2: 8 of 1,728 valid
// objects more than 1 px off every figure; 5 of 1,748 within 1 px).
constexpr double kPairsSamePixels = 1.0;
constexpr double kPairsAgreeFraction = 0.08;
// A confirmed pair is placed at the mean of the motion's edge and the
// pictures' (kPicturesShare of the way to the pictures'); on a mover no
// taller than a thin band may be (a tape, kBandThickness blocks), at
// kThinPicturesShare.  The motion's edge is where the threshold is crossed,
// which the noise moves on each row; over the band's 20-odd rows the noise
// averages out less than the pictures' detail does (the crowd's tape at
// noise 2: 4 of the 9 pairs off by more than 1 px, 2 at three to one).
constexpr double kPicturesShare = 0.5;
constexpr double kThinPicturesShare = 0.75;
constexpr double kThinMoverRows = kBandThickness * kBlockSize;
// A narrow mover's two views' motion fitting less well than this at its
// best shift is no one shape seen twice: the crowd's far figure's arm
// (5.5 px) read 8.4-9.7 px where its shape fit at 0.44-0.57, and 1.5 and
// 1.9 px off in 2 of the frames it fit at 0.6-0.7 over 60 s at noise 1;
// above, within 1 px (noise 1 and 2, 60 s).
constexpr double kShapeAgreement = 0.7;
// A narrow mover fewer rows high than this has no shape: a region 2 rows
// high read 3.0 px for 5.5 at noise 2, its shape fitting at 0.70.
constexpr double kShapeLeastRows = 4.0;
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
// Nor are two pieces one mover when together they are wider than this many
// times their disparity: 1.3 m for cameras 8 cm apart, two walkers side by
// side and not one with its arms out.
constexpr double kSameDepthWidth = 16.0;
// Nor are two pieces one mover when the gap between them is narrower than
// the wider piece and the smaller is at least this share of the taller's
// height: two arms beside a still torso lie further apart than either
// swings wide (1.3-3 times in the `two` scenario's near figure), and a hand
// held out beside a body is a fraction of its height (20 rows of 150 in
// core/matching/cut-region-not-a-size).  On the plaza footage at 16 px, 217
// of the 340 joins of pieces were of people walking side by side.
constexpr double kPieceHeightShare = 0.25;

// The disparity a pair of regions suggests: from an extremity pair clear of
// the borders where there is one, else from the centres.
double pair_disparity(const ReldispRegion &l, const ReldispRegion &r) {
  if (!l.left_at_border && !r.left_at_border) return l.x0 - r.x0;
  if (!l.right_at_border && !r.right_at_border) return l.x1 - r.x1;
  return 0.5 * ((l.x0 + l.x1) - (r.x0 + r.x1));
}

}  // namespace

namespace {

// The union of regions [first, first + n) of one camera: one object seen in
// pieces.
ReldispRegion union_of(const ReldispRegion *regions, int first, int n) {
  return region_union(regions + first, static_cast<size_t>(n));
}

// Whether regions [first, first + n) of one camera lie close enough beside
// each other to be pieces of one mover at disparity d: each within
// merge_distance of the next, within the narrower one's width (an arm
// swung out beside the torso), or within a gap that scales with the
// distance as their sizes do (the two arms of a torso too still to show).
// Without it, a mover far off that pairs with nothing would ride along
// with a good match for the motion it adds.
bool pieces_close(const ReldispParams &params, const ReldispRegion *regions,
                  int first, int n, double d) {
  double reach = regions[first].x1;
  for (int k = first + 1; k < first + n; k++) {
    const ReldispRegion &before = regions[k - 1], &next = regions[k];
    const double narrower = std::min(before.x1 - before.x0, next.x1 - next.x0);
    const double gap = next.x0 - reach;
    if (gap > std::max({static_cast<double>(params.merge_distance), narrower,
                        kSameDepthGap * std::fabs(d)}))
      return false;
    reach = std::max(reach, next.x1);
  }
  return true;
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

// Whether the pictures at an extremity fit at least this well (least)
// within the slack of the pair's disparity: one edge seen twice.
bool fits_at_pair(const Agreement &a, double least) {
  return a.correlation >= least && std::abs(a.shift) <= kExtremityShiftSlack;
}

// Whether the pair on the side other than near_side (0: the left-most, 1:
// the right-most) can be where one view shows a mover behind the near
// one's edge that the other view shows less of.  The far mover's edge
// shows in one view and is hidden behind the near mover in the other, so
// that pair lies between the far mover's disparity, never below
// infinity's (0), and the near mover's.
bool behind_edge(const ReldispParams &params, const ReldispRegion &l,
                 const ReldispRegion &r, int near_side) {
  const double near =
      (near_side == 0 ? l.x0 - r.x0 : l.x1 - r.x1) + params.disparity_offset;
  const double other =
      (near_side == 0 ? l.x1 - r.x1 : l.x0 - r.x0) + params.disparity_offset;
  return other >= 0.0 && other < near;
}

// The extremity pairs of l and r (clear of the borders) that the pictures
// show as one edge seen twice, each at its own pair's disparity, where
// the regions' widths differ by more than one mover's: kBothEdges, the
// side (0: the left-most, 1: the right-most) of a near mover's edge alone
// (behind_edge), or kNoEdge.  The right-most is not compared where the
// left-most does not fit and it could not stand alone.
constexpr int kBothEdges = -1;
constexpr int kNoEdge = -2;
int confirmed_edges(const ReldispParams &params, const ReldispRegion &l,
                    const ReldispRegion &r, const StereoViews &views) {
  const double left_x[2] = {l.x0, l.x1}, right_x[2] = {r.x0, r.x1};
  auto fits = [&](int side) {
    return fits_at_pair(
        extremity_agreement(views, side, left_x[side], right_x[side], l.y0,
                            l.y1, params.vertical_offset),
        kConfirmedEdgeAgreement);
  };
  const bool left_fits = fits(0);
  if (!left_fits && !behind_edge(params, l, r, 1)) return kNoEdge;
  const bool right_fits = fits(1);
  if (left_fits && right_fits) return kBothEdges;
  if (left_fits) return behind_edge(params, l, r, 0) ? 0 : kNoEdge;
  return right_fits ? 1 : kNoEdge;
}

// The quality of a match, in (0, 1], or 0 when the two cannot be one object.
// edge_only receives the side (0: the left-most, 1: the right-most) whose
// extremity pair alone the match stands on, or -1 for both.
double pair_gain(const ReldispParams &params, double max_disparity,
                 const ReldispRegion &l, const ReldispRegion &r,
                 const StereoViews *views, double skew, int &edge_only) {
  edge_only = -1;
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
    if (difference > allowed) {
      // Unless the pictures show each side's edge at its own pair: two
      // movers side by side at two depths (a walker and the part of one
      // behind it that it does not hide), which find_objects cuts apart
      // where the strips show both depths.  Or one side's: a near walker's
      // edge, where on the other side one view shows a mover behind it
      // that the other view shows less of (its pair there is neither
      // mover's).  A match that is two movers is worth less than one that
      // is one.
      const int edges = views ? confirmed_edges(params, l, r, *views) : kNoEdge;
      if (edges == kNoEdge) return 0.0;
      if (edges != kBothEdges) edge_only = edges;
      return kSideBySideQuality * (1.0 - 0.5 * std::min(cost, 1.5));
    }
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
    const double dy =
        rows_placed ? boxes_vertical_offset(l.y0 - r.y0, true, l.y1 - r.y1,
                                            true, params.vertical_offset)
                    : params.vertical_offset;
    const Agreement agreement =
        patch_agreement(*views, l, pair_disparity(l, r), dy);
    if (std::isfinite(agreement.correlation)) {
      // Pictures that do not correlate near the pair's disparity are not
      // the same thing seen twice, unless they show mostly what does not
      // move.
      if (agreement.correlation < kMinimumAgreement) {
        const double moving_share =
            std::min(l.moving_pixels / std::max(1.0, lw * lh),
                     r.moving_pixels / std::max(1.0, rw * rh));
        return moving_share < kSparseMotion ? kSparseQuality * quality : 0.0;
      }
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

// Whether a match's two extremity pairs, where both are clear of the
// borders, agree on one depth.  A region whose sides are at two depths
// (a walker and the part of a far one it does not hide) has a mean where
// nothing is, which is no evidence that a neighbour is the same mover.
bool sides_agree(const RegionMatch &m) {
  const ReldispRegion &l = m.left, &r = m.right;
  if (l.left_at_border || r.left_at_border || l.right_at_border ||
      r.right_at_border)
    return true;
  return !too_far_apart(l.x0 - r.x0, l.x1 - r.x1);
}

// Neighbouring objects at the same depth, sharing rows and close beside
// each other, are the pieces of one mover (two swinging arms beside a still
// torso): one object.  Two that are close beside each other for their
// widths, and alike enough in height to be a mover each, are two movers
// side by side.
void merge_same_depth(const ReldispParams &params, const ReldispRegion *left,
                      const ReldispRegion *right,
                      std::vector<RegionMatch> &matches) {
  for (size_t k = 0; k + 1 < matches.size();) {
    const RegionMatch &a = matches[k], &b = matches[k + 1];
    double da = 0.0, db = 0.0;
    const bool measured = match_disparity(a, da) && match_disparity(b, db);
    // A region a side of the picture cuts off is no mover's size: beside
    // the far figure's arm, what the right border cut of two walkers
    // (99 px) took in the arm 83 px away.
    auto size_of = [](const RegionMatch &m) {
      const bool cut = m.left.left_at_border || m.left.right_at_border ||
                       m.right.left_at_border || m.right.right_at_border;
      return cut ? 0.0 : m.left.x1 - m.left.x0;
    };
    const double wa = size_of(a), wb = size_of(b);
    const double shorter =
        std::max(1.0, std::min(a.left.y1 - a.left.y0, b.left.y1 - b.left.y0));
    const double taller =
        std::max(a.left.y1 - a.left.y0, b.left.y1 - b.left.y0);
    const double overlap =
        std::min(a.left.y1, b.left.y1) - std::max(a.left.y0, b.left.y0);
    const double gap = b.left.x0 - a.left.x1;
    const bool same_depth =
        measured && a.edge_only < 0 && b.edge_only < 0 && sides_agree(a) &&
        sides_agree(b) &&
        std::fabs(da - db) <=
            std::max(kSameDepthPixels, kSameDepthFraction * std::max(da, db));
    // Beside each other: within the larger's width, or within a gap that
    // scales with the distance as their sizes do (a few times their
    // disparity, half a metre for cameras 8 cm apart).
    const double allowed_gap =
        std::max({static_cast<double>(params.merge_distance), wa, wb,
                  kSameDepthGap * std::max(da, db)});
    const bool beside =
        overlap >= kMinimumRowOverlap * shorter && gap <= allowed_gap &&
        b.left.x1 - a.left.x0 <= kSameDepthWidth * std::max(da, db);
    // Divided from each other as two movers (block-division.cpp) in
    // either view, they are not one mover's pieces.
    const bool divided = a.left.right_divided || a.right.right_divided ||
                         b.left.left_divided || b.right.left_divided;
    const bool side_by_side =
        gap < std::max(a.left.x1 - a.left.x0, b.left.x1 - b.left.x0) &&
        shorter >= kPieceHeightShare * taller;
    if (!same_depth || !beside || divided || side_by_side) {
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
  std::vector<int> step_edge(best.size(), -1);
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
          const double d = pair_disparity(l, r);
          int edge_only = -1;
          const double quality =
              pieces_close(params, left, i - a, a, d) &&
                      pieces_close(params, right, j - b, b, d)
                  ? pair_gain(params, max_disparity, l, r, views, skew,
                              edge_only)
                  : 0.0;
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
            step_edge[static_cast<size_t>(i) * stride + j] = edge_only;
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
      m.edge_only = step_edge[static_cast<size_t>(i) * stride + j];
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

bool too_far_apart(double a, double b) {
  return std::fabs(a - b) >
         std::max(kPairsSamePixels,
                  kPairsAgreeFraction * std::max(std::fabs(a), std::fabs(b)));
}

bool thin_mover(const ReldispObject &o) {
  return std::min(o.left.y1 - o.left.y0, o.right.y1 - o.right.y0) <=
         kThinMoverRows;
}

bool band_piece(const ReldispObject &o) {
  return thin_mover(o) &&
         std::min(o.left.x1 - o.left.x0, o.right.x1 - o.right.x0) >=
             2.0 * kThinMoverRows;
}

ReldispRegion box_region(const ReldispCameraMotion &box) {
  ReldispRegion region{};
  region.x0 = box.x0;
  region.x1 = box.x1;
  region.y0 = box.y0;
  region.y1 = box.y1;
  return region;
}

double boxes_vertical_offset(double tops, bool tops_clear, double bottoms,
                             bool bottoms_clear, double expected) {
  if (!tops_clear && !bottoms_clear) return expected;
  if (!tops_clear) return bottoms;
  if (!bottoms_clear) return tops;
  // Their mean would be neither: the far figure's arm, its top found a
  // block lower in one view, was compared 3.5 rows off and refused.
  if (std::fabs(tops - bottoms) > kSameEdgesPixels)
    return std::fabs(tops - expected) <= std::fabs(bottoms - expected)
               ? tops
               : bottoms;
  return 0.5 * (tops + bottoms);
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

void refuse_pairs(const ReldispParams &params, int width, ReldispObject &o) {
  o.leftmost_valid = o.rightmost_valid = 0;
  measure_pairs(params, width, o);
}

namespace {

// Whether a mover is narrower in either view than the band an extremity's
// pictures are compared in: the band shows what lies beside it.
bool too_narrow_for_edges(const ReldispObject &o) {
  return std::min(o.left.x1 - o.left.x0, o.right.x1 - o.right.x0) <
         kExtremityBand;
}

// What a narrow mover's shape says of its pairs.
enum class Shape {
  kUntold,   // nothing to compare: cut by a side, a row or two high, or
             // too little motion
  kOne,      // one shape seen twice: the pairs are placed at its disparity
  kRefuted,  // no one shape near the pairs
};

// A narrow mover's pairs from its shape (shape_agreement): both at the
// disparity the two views' motion fits best at, where it fits at least
// kShapeAgreement well inside the search (agreement receives how well);
// refuted where it fits less well or only at the search's end, since each
// extremity is then a pixel of a shape no picture can confirm (the far
// figure's arm tip, 8-10 px wide, read 8.1 and 8.9 px for 5.5 at noise 2,
// the pictures at both ends fitting there, where the shape fits at 5.6).
Shape measure_by_shape(const ReldispParams &params, int width,
                       const StereoViews &views, ReldispObject &o,
                       double vertical_offset, double &agreement) {
  int *valid[2] = {&o.leftmost_valid, &o.rightmost_valid};
  double *disparity[2] = {&o.leftmost_disparity, &o.rightmost_disparity};
  double sum = 0.0;
  int pairs = 0;
  for (int k = 0; k < 2; k++)
    if (*valid[k]) {
      sum += *disparity[k];
      pairs++;
    }
  // Cut by a side of the picture in either view, or a row or two high
  // (the noise's own), it shows no whole shape to compare.
  const ReldispCameraMotion &l = o.left, &r = o.right;
  const bool cut = l.left_at_border || l.right_at_border || l.top_at_border ||
                   l.bottom_at_border || r.left_at_border ||
                   r.right_at_border || r.top_at_border || r.bottom_at_border;
  if (pairs == 0 || cut || std::min(l.y1 - l.y0, r.y1 - r.y0) < kShapeLeastRows)
    return Shape::kUntold;
  const double guess = sum / pairs;
  const Agreement shape =
      shape_agreement(views, box_region(l), guess, vertical_offset);
  if (!std::isfinite(shape.correlation)) return Shape::kUntold;
  if (shape.correlation < kShapeAgreement ||
      std::abs(shape.shift) >= kShapeSearch)
    return Shape::kRefuted;
  for (int k = 0; k < 2; k++)
    if (*valid[k]) *disparity[k] = std::lround(guess) - shape.peak;
  measure_pairs(params, width, o);
  agreement = shape.correlation;
  return Shape::kOne;
}

}  // namespace

double confirm_extremity_pairs(const ReldispParams &params, int width,
                               const StereoViews *views, ReldispObject &o,
                               bool (*pictures_refute)[2]) {
  const ReldispCameraMotion &l = o.left, &r = o.right;
  int *valid[2] = {&o.leftmost_valid, &o.rightmost_valid};
  double *refined[2] = {&o.leftmost_disparity, &o.rightmost_disparity};
  const double disparity[2] = {o.leftmost_disparity, o.rightmost_disparity};
  const bool both = o.leftmost_valid && o.rightmost_valid;
  // Two pairs that agree to a pixel confirm each other.
  const bool same =
      both && std::fabs(disparity[0] - disparity[1]) <= kPairsSamePixels;
  // Within what one mover's depth and its edges' thresholding give, they
  // stand unless the pictures refute one and confirm the other.
  const bool far_apart = too_far_apart(disparity[0], disparity[1]);
  const bool rows_placed = (!l.top_at_border && !r.top_at_border) ||
                           (!l.bottom_at_border && !r.bottom_at_border);
  const double dy = rows_placed ? o.vertical_offset : params.vertical_offset;
  // A mover too narrow for edges of its own is measured by its shape where
  // that tells; else by the pictures at its ends, as any mover.
  const bool narrow = too_narrow_for_edges(o);
  if (views && narrow) {
    double agreement = 0.0;
    switch (measure_by_shape(params, width, *views, o, dy, agreement)) {
      case Shape::kOne:
        return agreement;
      case Shape::kRefuted:
        refuse_pairs(params, width, o);
        return 0.0;
      case Shape::kUntold:
        break;
    }
  }
  const double left_x[2] = {l.x0, l.x1}, right_x[2] = {r.x0, r.x1};
  // Each pair left alone, or the two that disagree: the pictures at each
  // extremity say which is one edge seen twice.
  bool agrees[2] = {false, false}, refuted[2] = {false, false};
  // Where the pictures fit well beyond the slack: how far from the pair
  // (px), 0 elsewhere; and whether that is a place, a peak short of the
  // search's end.
  int placed_elsewhere[2] = {0, 0};
  bool placed_inside[2] = {false, false};
  double evidence[2] = {kUnknownEvidence, kUnknownEvidence};
  // Whether the pictures, with texture to tell, fit less well than one
  // edge seen twice does.
  bool weak[2] = {false, false};
  // Whether they fit nowhere near the pair: no edge of this mover seen
  // twice.
  bool unfit[2] = {false, false};
  for (int k = 0; k < 2 && views; k++) {
    if (!*valid[k]) continue;
    const Agreement a =
        extremity_agreement(*views, k, left_x[k], right_x[k], l.y0, l.y1, dy);
    if (!std::isfinite(a.correlation)) continue;
    weak[k] = a.correlation < kConfirmedEdgeAgreement;
    unfit[k] = a.correlation < kMinimumExtremityAgreement;
    agrees[k] = fits_at_pair(a, kMinimumExtremityAgreement);
    refuted[k] = !agrees[k];
    if (pictures_refute) (*pictures_refute)[k] = refuted[k];
    if (a.correlation >= kMinimumExtremityAgreement && !agrees[k]) {
      placed_elsewhere[k] = a.shift;
      placed_inside[k] = std::abs(a.shift) < kExtremitySearch;
    }
    // Two pairs that agree stand by each other, unless the pictures place
    // one elsewhere; best at the search's end nearer than the pair, they
    // may fit further on, as far as a faint edge's threshold misplaces it
    // (the crowd at noise 2, frame 461: a figure's edge at 12.1 px read 9.1
    // beside another's at 9.0, the pictures fitting 3 px nearer).  A peak
    // short of the wider search's end is a place.  Not farther than the
    // pair: there the band shows the background the mover uncovers, which
    // fits at its own depth (a mover at 3.4 px before a wall at 0).
    if (same && !agrees[k] && a.shift == -kExtremitySearch) {
      const Agreement further =
          extremity_agreement(*views, k, left_x[k], right_x[k], l.y0, l.y1, dy,
                              kWidestExtremitySearch);
      if (std::isfinite(further.correlation) &&
          further.correlation >= kMinimumExtremityAgreement &&
          further.shift <= -kExtremitySearch &&
          further.shift > -kWidestExtremitySearch) {
        placed_elsewhere[k] = further.shift;
        placed_inside[k] = true;
      }
    }
    evidence[k] = agrees[k] ? a.correlation : kDoubtedEvidence;
    // The motion's edge lies where the filtered difference crosses the
    // threshold, which the noise moves by about a pixel in each view on
    // its own; the pictures' detail at the edge places it apart from the
    // threshold.  Where they confirm the pair, it is between the two.
    if (agrees[k]) {
      const double pictures = std::lround(left_x[k] - right_x[k]) - a.peak;
      const double share = thin_mover(o) ? kThinPicturesShare : kPicturesShare;
      *refined[k] = (1.0 - share) * disparity[k] + share * pictures;
    }
  }
  if (same) {
    // Unless the pictures place both edges elsewhere by one shift: then
    // the two pairs agree because both of one view's edges moved alike.
    // Along the tape's thin stripes the motion reaches as far as the
    // columns keep min_pixels moving pixels, which one view's sampling
    // decides by a few px: a piece of it read 9.5 and 10.4 px at both
    // ends for 12.7, where the pictures fit 3 px further.  Shifts of
    // opposite signs say a width, not a place: the bands show what the
    // mover uncovered, at the background's depth.
    const bool misplaced_together =
        placed_elsewhere[0] * placed_elsewhere[1] > 0 &&
        std::abs(placed_elsewhere[0] - placed_elsewhere[1]) <= kSameShiftSlack;
    // A mover narrower than the band whose shape did not tell (cut by a
    // side, a row or two high) has no edges of its own to tell its partner
    // by either, only its shape, which any speck on its rows nearly
    // shares: where the pictures at neither end fit as one edge seen twice
    // does, the two pairs agree by chance (at noise 2 such tips read
    // 2.2-8.5 px for 5.5, frames 23 and 297, where the pictures fit
    // nowhere, and 301, where they fit at 0.54 and 0.57 for 8.5 and 8.9).
    const bool refused = misplaced_together || (narrow && weak[0] && weak[1]);
    if (refused) o.leftmost_valid = o.rightmost_valid = 0;
    // One the pictures place elsewhere, at a peak inside the search and
    // not at its end, where they confirm the other, agrees with it by
    // chance: a region that joins a figure to a piece of the tape ended
    // at the tape's edge 2 px from where the pictures put it (frame 169).
    // Only the confirmed one stands.  A best shift at the search's end is
    // no place: the band still fits better further on, as the background
    // it uncovers does.  Nor does one whose pictures fit nowhere near it
    // where the other's confirm it: a region joining a near walker's arm
    // to a farther figure's side ended at the arm's tip in one view and
    // 5 px in from it in the other, which a thin tip's threshold decides,
    // and its pair read the farther figure's 5.5-7 px for 11-13 (the crowd
    // at noise 2, frame 430, and with the right view 6 px lower, frame
    // 195, where the pictures fit at 0.04 there and 0.95 6 px nearer).
    for (int k = 0; k < 2 && !refused; k++)
      if ((placed_inside[k] || unfit[k]) && agrees[1 - k]) *valid[k] = 0;
    measure_pairs(params, width, o);
    return refused ? 0.0 : 1.0;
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
    // pictures confirm it as well as one edge seen twice does; the other
    // camera may not see that thing at all (the vtest footage with the
    // views 2 px apart vertically, frame 185: a mover at the right border
    // read -0.1 px for 8, the pictures fitting at 0.52).
    const bool cut_outside = l.left_at_border || r.right_at_border;
    for (int k = 0; k < 2; k++)
      if (refuted[k] || (views && cut_outside && (!agrees[k] || weak[k])))
        *valid[k] = 0;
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

}  // namespace reldisp
