// SPDX-License-Identifier: LGPL-2.1-or-later
//
// One frame's objects from the two cameras' regions: matched, their
// extremity pairs confirmed by the pictures and checked for depth, cut
// where one region is two movers, followed by the tracker, nearest valid
// first.

#include "object-finding.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "camera-motion.hpp"
#include "objects.hpp"
#include "patch-agreement.hpp"

namespace reldisp {

namespace {

// Cameras closer in time than this (s) saw one instant.
constexpr double kTogetherSkew = 1e-3;

// An object with less evidence than this (match quality times how well the
// pictures bear its pairs out, 0..1) has its pairs checked against the
// depth of the pictures inward of them.
constexpr double kDoubtfulEvidence = 0.5;

// A division's columns in one view lie within this many px of the same
// place's in the other where both views were divided alike (a block or
// two, each view's blocks on its own grid).
constexpr double kDivisionAgreement = 8.0;

// A pair beside a side ended by a division stands where the division's
// columns agree with it: each view divided alike, at one mover's depth.
// Where they do not, the views were divided differently, and the pair may
// join one view's mover to another's (a walker beside a tape: the right
// view's region ended 44 px short of the left view's).
void check_beside_division(ReldispObject &object) {
  int *valid[2] = {&object.leftmost_valid, &object.rightmost_valid};
  const double disparity[2] = {object.leftmost_disparity,
                               object.rightmost_disparity};
  const ReldispCameraMotion &l = object.left, &r = object.right;
  // Divided in either view, and at no border of the picture in either.
  const bool divided[2] = {(l.left_divided || r.left_divided) &&
                               l.left_at_border == l.left_divided &&
                               r.left_at_border == r.left_divided,
                           (l.right_divided || r.right_divided) &&
                               l.right_at_border == l.right_divided &&
                               r.right_at_border == r.right_divided};
  for (int side = 0; side < 2; side++) {
    const int other = 1 - side;
    if (divided[side] && *valid[other] &&
        std::fabs(disparity[side] - disparity[other]) > kDivisionAgreement)
      *valid[other] = 0;
  }
}

// The object of one region per camera (or of each camera's whole motion):
// its boxes, and the pairs that can be compared.
void fill_object(const ReldispParams &p, int width,
                 const ReldispCameraMotion &left,
                 const ReldispCameraMotion &right, ReldispObject &object) {
  std::memset(&object, 0, sizeof(object));
  object.left = left;
  object.right = right;

  // The same object in both views (same rows), and a frame whose motion
  // means something (no global brightness change).
  // An edge at a border in either view is clipped there, so it says nothing
  // about the rows; of the others one must agree (a faint top, a head moving
  // barely above the threshold, may be found in one view only).
  const double vo = p.vertical_offset;
  const bool top_clipped = left.top_at_border || right.top_at_border;
  const bool bottom_clipped = left.bottom_at_border || right.bottom_at_border;
  const bool tops_agree = !top_clipped && std::fabs(left.y0 - right.y0 - vo) <=
                                              p.vertical_tolerance;
  const bool bottoms_agree =
      !bottom_clipped &&
      std::fabs(left.y1 - right.y1 - vo) <= p.vertical_tolerance;
  const bool rows_agree =
      tops_agree || bottoms_agree || (top_clipped && bottom_clipped);
  const bool comparable =
      rows_agree && !left.brightness_change && !right.brightness_change;

  object.leftmost_disparity = left.x0 - right.x0;
  object.rightmost_disparity = left.x1 - right.x1;
  object.leftmost_valid =
      comparable && !left.left_at_border && !right.left_at_border;
  object.rightmost_valid =
      comparable && !left.right_at_border && !right.right_at_border;
  check_beside_division(object);

  object.vertical_offset =
      reldisp::boxes_vertical_offset(left.y0 - right.y0, !top_clipped,
                                     left.y1 - right.y1, !bottom_clipped, vo);

  reldisp::measure_pairs(p, width, object);
}

// A region as the camera motion of one object: the region's box and borders
// with the camera-wide threshold, noise and brightness.
ReldispCameraMotion region_motion(const ReldispCameraMotion &camera,
                                  const ReldispRegion &region) {
  ReldispCameraMotion m = camera;
  reldisp::set_motion_box(m, region);
  return m;
}

void prepare_depth_check(ObjectFinding &f, const reldisp::StereoViews &views,
                         int width, const ReldispResult *result) {
  const ReldispParams &p = f.params;
  const double thresholds[2] = {result->cameras[0].threshold,
                                result->cameras[1].threshold};
  const reldisp::DepthSearch search{
      p.min_disparity - p.disparity_offset,
      reldisp::largest_disparity(p, width) - p.disparity_offset,
      p.vertical_offset};
  f.depth_check.prepare(views, thresholds, search);
}

// A match the pictures bear out on one side only: the other side's pair
// is no edge seen twice (one view shows a mover behind the near one that
// the other view shows less of), and is not reported.
void keep_edge_only(const ReldispParams &p, int width,
                    const reldisp::RegionMatch &m, ReldispObject &o) {
  if (m.edge_only < 0) return;
  (m.edge_only == 0 ? o.rightmost_valid : o.leftmost_valid) = 0;
  reldisp::measure_pairs(p, width, o);
}

// An extremity pair whose disparity the pictures inward of it, in either
// view, do not have is two movers' edges, not one edge seen twice.
// pictures_refute: whether the pictures at each extremity did not confirm
// its pair (confirm_extremity_pairs).
void refuse_contradicted_pairs(ObjectFinding &f, const reldisp::RegionMatch &m,
                               int width, ReldispObject &o,
                               const bool (&pictures_refute)[2]) {
  const bool both = o.leftmost_valid && o.rightmost_valid;
  int *valid[2] = {&o.leftmost_valid, &o.rightmost_valid};
  const double disparity[2] = {o.leftmost_disparity, o.rightmost_disparity};
  bool refused = false;
  for (int side = 0; side < 2; side++) {
    if (!*valid[side]) continue;
    if (f.depth_check.contradicts(RELDISP_CAMERA_LEFT, side, m.left,
                                  disparity[side]) ||
        f.depth_check.contradicts(RELDISP_CAMERA_RIGHT, side, m.right,
                                  disparity[side])) {
      *valid[side] = 0;
      refused = true;
    }
  }
  // Two pairs that agreed stood by each other: with one refused, the
  // other stands on its own pictures (the crowd at noise 2, frame 40: a
  // region over the tape and two figures read 15.0 px at both ends, where
  // nothing is, the pictures at both ends fitting nowhere).
  if (refused && both)
    for (int side = 0; side < 2; side++)
      if (*valid[side] && pictures_refute[side]) *valid[side] = 0;
  if (refused) reldisp::measure_pairs(f.params, width, o);
}

// What the strips inward of an object's extremity on side (0: the
// left-most, 1: the right-most) say of its pair there: borne out where
// they are in either view, untold where they tell nothing in both (a
// mover too small for them, the far figure's arm), doubted otherwise.
reldisp::DepthCheck::Support pair_support(ObjectFinding &f,
                                          const ReldispObject &o, int side) {
  using Support = reldisp::DepthCheck::Support;
  const double d = side == 0 ? o.leftmost_disparity : o.rightmost_disparity;
  const Support left = f.depth_check.support(RELDISP_CAMERA_LEFT, side,
                                             reldisp::box_region(o.left), d);
  const Support right = f.depth_check.support(RELDISP_CAMERA_RIGHT, side,
                                              reldisp::box_region(o.right), d);
  if (left == Support::kBorne || right == Support::kBorne)
    return Support::kBorne;
  if (left == Support::kUntold && right == Support::kUntold)
    return Support::kUntold;
  return Support::kDoubted;
}

// Of two pairs (two_pairs_inside), the one the pictures at the
// extremities left standing: the two views' regions hold different things
// (one view's region ends where the other's does not), and that the
// pictures fit at its extremity may be a texture that repeats (the
// barrier tape's stripes, a period away: the vtest footage with the views
// 2 px apart vertically, frame 574, 60.2 px for 32).  It stands unless the
// strips inward of it doubt it, or, on a piece of a band, where they do
// not bear it out (too few rows to tell: a piece of the tape 4 rows high
// read 79.7 px for 64 where the views' exposures differ, frame 477).
void refuse_unborne_pair(ObjectFinding &f, int width, ReldispObject &o) {
  using Support = reldisp::DepthCheck::Support;
  const Support support = pair_support(f, o, o.leftmost_valid ? 0 : 1);
  if (support == Support::kBorne ||
      (support == Support::kUntold && !reldisp::band_piece(o)))
    return;
  reldisp::refuse_pairs(f.params, width, o);
}

// Whether an object clear of the borders has two pairs for the pictures
// to choose between: both valid, or at disparities too far apart for one
// mover (one refused already, its disparity still one view's extremity).
bool two_pairs_inside(const ReldispObject &o) {
  const ReldispCameraMotion &l = o.left, &r = o.right;
  if (l.left_at_border || l.right_at_border || r.left_at_border ||
      r.right_at_border)
    return false;
  return (o.leftmost_valid && o.rightmost_valid) ||
         reldisp::too_far_apart(o.leftmost_disparity, o.rightmost_disparity);
}

// Whether both of an object's pairs stand, too far apart for one mover.
bool pairs_part(const ReldispObject &o) {
  return o.leftmost_valid && o.rightmost_valid &&
         reldisp::too_far_apart(o.leftmost_disparity, o.rightmost_disparity);
}

// One object's two movers on either side of left-view column cut, each
// with its own pair: left_one and right_one both hold the object, and
// each keeps its outer pair; the cut is its box's other end, not a pair.
// Where right_from is given, the right one begins there instead (the far
// side of a gap between the two).
void cut_in_two(const ReldispParams &p, int width, double cut,
                ReldispObject &left_one, ReldispObject &right_one,
                double right_from = NAN) {
  if (!std::isfinite(right_from)) right_from = cut;
  left_one.left.x1 = cut;
  left_one.right.x1 = cut - left_one.leftmost_disparity;
  left_one.rightmost_valid = 0;
  left_one.rightmost_disparity = left_one.leftmost_disparity;
  right_one.left.x0 = right_from;
  right_one.right.x0 = right_from - right_one.rightmost_disparity;
  right_one.leftmost_valid = 0;
  right_one.leftmost_disparity = right_one.rightmost_disparity;
  reldisp::measure_pairs(p, width, left_one);
  reldisp::measure_pairs(p, width, right_one);
}

// An object whose two pairs both stand, too far apart for one mover, is
// two movers side by side in one region (a near walker and the part of a
// far one it does not hide): where the strips show each pair's depth on
// its side, it is cut in two, each with its own pair, instead of
// reporting their mean, a depth where nothing is.  o keeps the left one,
// right_one receives the other.
bool divide_side_by_side(ObjectFinding &f, const reldisp::RegionMatch &m,
                         int width, ReldispObject &o,
                         ReldispObject &right_one) {
  if (!pairs_part(o)) return false;
  const double cut =
      f.depth_check.divide(m.left, o.leftmost_disparity, o.rightmost_disparity);
  if (!std::isfinite(cut) || cut <= o.left.x0 || cut >= o.left.x1) return false;
  right_one = o;
  cut_in_two(f.params, width, cut, o, right_one);
  return true;
}

// A mover found inside a region by its depth: its strips across at least
// kInnerLeastStrips strips (8 px each at 640x480), apart from the pairs
// of the region's objects by more than kInnerApartPixels or
// kInnerApartFraction of its disparity (one mover's depth).
constexpr int kInnerLeastStrips = 4;
constexpr double kInnerApartPixels = 2.0;
constexpr double kInnerApartFraction = 0.15;
// Its edges are looked for every kInnerEdgeStep px outward of its strips,
// where the pictures still fit as an edge seen twice (correlation), and
// its two pairs must agree within kInnerPairsAgree px.
constexpr double kInnerEdgeStep = 4.0;
constexpr double kInnerEdgeAgreement = 0.65;
constexpr double kInnerPairsAgree = 1.0;
// A region matched with nothing is no evidence of one thing in both views.
constexpr double kUnmatchedQuality = 0.5;
// How near an end of an object's box a mover found inside it reaches to
// be the object's own mover (px, a strip at 640x480).
constexpr double kInnerEndReach = 8.0;

// Whether a disparity is another mover's than every valid pair of the
// n objects at own: apart by more than one mover's depth.
bool apart_from_pairs(const ReldispObject *own, int n, double disparity) {
  const double apart =
      std::max(kInnerApartPixels, kInnerApartFraction * disparity);
  for (int k = 0; k < n; k++) {
    const ReldispObject &o = own[k];
    if (o.leftmost_valid &&
        std::fabs(disparity - o.leftmost_disparity) <= apart)
      return false;
    if (o.rightmost_valid &&
        std::fabs(disparity - o.rightmost_disparity) <= apart)
      return false;
  }
  return true;
}

// Ends side (0 left, 1 right) of o's boxes in both views where o now
// ends, at a side of the picture (at_border) or not; no longer at a
// division of the motion, which ended the region it came from.
void end_side(ReldispObject &o, int side, int at_border) {
  for (ReldispCameraMotion *box : {&o.left, &o.right}) {
    (side == 0 ? box->left_at_border : box->right_at_border) = at_border;
    (side == 0 ? box->left_divided : box->right_divided) = 0;
  }
}

// A mover at its own depth inside a region that holds others (a near
// walker with farther figures sticking out on both sides, or a region the
// other view splits otherwise and nothing matched): the region's
// extremities are the others', so its edges are no extremities, only
// where the strips pass to its depth.  Where the pictures fit at an edge
// clear of the borders (at both, at one disparity), it is an object of
// its own (inner, with evidence), its pairs at those edges, its boxes'
// other fields from o; an edge the pictures do not bear out is its box's
// end, not a pair.
bool measure_run(ObjectFinding &f, const reldisp::RegionMatch &m, int width,
                 const reldisp::StereoViews &views,
                 const reldisp::DepthCheck::Run &run, const ReldispObject &o,
                 ReldispObject &inner, double &evidence) {
  double refined[2], correlation = 1.0;
  bool found[2], at_border[2];
  double edges[2] = {run.x0, run.x1};
  const double outer[2] = {run.outer0, run.outer1};
  for (int side = 0; side < 2; side++) {
    // The edge lies between the run's last strip and the next that tells
    // another depth: the outermost place the pictures still fit, going out
    // from the run; beyond it they show what lies behind.
    reldisp::Agreement a{NAN, 0};
    const double step = side == 0 ? -kInnerEdgeStep : kInnerEdgeStep;
    for (double x = edges[side]; side == 0 ? x >= outer[0] : x <= outer[1];
         x += step) {
      const reldisp::Agreement at = reldisp::extremity_agreement(
          views, side, x, x - run.disparity, m.left.y0, m.left.y1,
          f.params.vertical_offset, reldisp::kWidestExtremitySearch);
      if (!std::isfinite(at.correlation)) continue;
      if (at.correlation < kInnerEdgeAgreement ||
          std::abs(at.shift) >= reldisp::kWidestExtremitySearch)
        break;
      a = at;
      edges[side] = x;
    }
    // An edge at a border is where the picture ends, not the mover.
    const double x = edges[side], other_x = x - run.disparity;
    at_border[side] =
        side == 0 ? std::min(x, other_x) <= f.params.border_margin
                  : std::max(x, other_x) >= width - f.params.border_margin;
    found[side] = std::isfinite(a.correlation) && !at_border[side];
    if (!found[side]) continue;
    refined[side] = std::lround(run.disparity) - a.peak;
    correlation = std::min(correlation, a.correlation);
  }
  if (!found[0] && !found[1]) return false;
  if (found[0] && found[1] &&
      std::fabs(refined[0] - refined[1]) > kInnerPairsAgree)
    return false;
  for (int side = 0; side < 2; side++)
    if (!found[side]) refined[side] = refined[1 - side];
  inner = o;
  inner.left.x0 = edges[0];
  inner.left.x1 = edges[1];
  inner.right.x0 = edges[0] - refined[0];
  inner.right.x1 = edges[1] - refined[1];
  end_side(inner, 0, at_border[0]);
  end_side(inner, 1, at_border[1]);
  inner.leftmost_disparity = refined[0];
  inner.rightmost_disparity = refined[1];
  inner.leftmost_valid = found[0];
  inner.rightmost_valid = found[1];
  reldisp::measure_pairs(f.params, width, inner);
  evidence = m.quality * correlation;
  return true;
}

// An object of one region per view whose two pairs agree as one mover's
// and that the pictures bear out: no other mover is looked for inside it.
bool settled(const ReldispObject &o, double evidence,
             const reldisp::RegionMatch &m) {
  return o.leftmost_valid && o.rightmost_valid &&
         !reldisp::too_far_apart(o.leftmost_disparity, o.rightmost_disparity) &&
         evidence >= kDoubtfulEvidence && m.left_count == 1 &&
         m.right_count == 1;
}

// Whether a valid object is confident enough to report (min_confidence).
bool confident(const ReldispParams &p, const ReldispObject &o,
               double evidence) {
  return o.valid && reldisp::confidence_of(o, evidence) >= p.min_confidence;
}

// Whether a mover found inside an object's box reaches one of its ends
// (within a strip): the object's own mover, at the edge its pair could
// not be taken at.
bool reaches_end(const ReldispObject &inner, const ReldispObject &o) {
  return inner.left.x0 <= o.left.x0 + kInnerEndReach ||
         inner.left.x1 >= o.left.x1 - kInnerEndReach;
}

// The movers inside m's left region at depths other than the pairs of
// the n_own objects made of m (at own, with their evidence at
// own_evidence, or null where they are not reported), each an object of
// its own with the first one's boxes, into out (room for room of them,
// with their evidence); returns how many.  One that reaches an end of an
// own object without a valid pair is that object's mover (a walker cut
// by the border, whose pair at its other edge the pictures did not
// confirm): it takes that object's place, keeping its regions, so that
// the mover keeps its track.
int add_movers_inside(ObjectFinding &f, const reldisp::RegionMatch &m,
                      int width, const reldisp::StereoViews &views,
                      ReldispObject *own, double *own_evidence, int n_own,
                      ReldispObject *out, double *evidence, int room) {
  int added = 0;
  // A frame whose brightness changed too much to compensate has no pairs.
  if (own[0].left.brightness_change || own[0].right.brightness_change)
    return added;
  for (const reldisp::DepthCheck::Run &run :
       f.depth_check.runs(m.left, kInnerLeastStrips)) {
    if (added >= room) break;
    if (!apart_from_pairs(own, n_own, run.disparity) ||
        !measure_run(f, m, width, views, run, own[0], out[added],
                     evidence[added]))
      continue;
    int replaced = -1;
    for (int k = 0; k < n_own && own_evidence && replaced < 0; k++)
      if (!own[k].valid && reaches_end(out[added], own[k]) &&
          confident(f.params, out[added], evidence[added]))
        replaced = k;
    if (replaced < 0) {
      added++;
      continue;
    }
    ReldispObject &o = own[replaced];
    const int left_region = o.left_region, right_region = o.right_region;
    o = out[added];
    o.left_region = left_region;
    o.right_region = right_region;
    own_evidence[replaced] = evidence[added];
  }
  return added;
}

// Whether the strips inward of an object's extremity on side, in both
// views taken together, fit the other side's pair's disparity clearly
// better than its own.
bool strips_show_other(ObjectFinding &f, const ReldispObject &o, int side) {
  const double d[2] = {o.leftmost_disparity, o.rightmost_disparity};
  return f.depth_check.prefers(RELDISP_CAMERA_LEFT, side,
                               reldisp::box_region(o.left), d[side],
                               d[1 - side]) +
             f.depth_check.prefers(RELDISP_CAMERA_RIGHT, side,
                                   reldisp::box_region(o.right), d[side],
                                   d[1 - side]) <
         0;
}

// Whether the strips inward of both of an object's pairs bear them out
// and fit no other disparity better.
bool pairs_borne(ObjectFinding &f, const ReldispObject &o) {
  using Support = reldisp::DepthCheck::Support;
  for (int side : {0, 1})
    if (pair_support(f, o, side) != Support::kBorne ||
        strips_show_other(f, o, side))
      return false;
  return true;
}

// An object whose two pairs both stand, too far apart for one mover, that
// the strips could not cut in two (divide_side_by_side: the farther mover
// too narrow for them, the far figure's arm beside a walker passing it),
// where the strips bear out both pairs and the farther mover was followed
// at its depth: it is cut where the nearer mover's strips end, or where
// they do not tell, as far in from the farther extremity as that mover
// was wide.  o keeps the nearer pair, farther receives the other, each
// its side of the cut.  Without this the nearer pair stands alone
// (keep_nearer_mover) and the farther mover, rightly paired, is not
// measured.  Not on a farther pair the strips say nothing of (on the
// plaza footage with the views exposed differently such pairs read
// 13-27 px off), nor without the track (a walker's two pairs parted by a
// time offset not yet known were split, and the offset never known).
// The caller has asked pairs_part() and pairs_borne(), as for
// divide_at_gap().
bool split_farther_mover(ObjectFinding &f, int width, ReldispObject &o,
                         ReldispObject &farther) {
  const int nearer = o.leftmost_disparity < o.rightmost_disparity ? 1 : 0;
  const double d[2] = {o.leftmost_disparity, o.rightmost_disparity};
  // Two pairs apart may also be one mover's, seen by cameras whose time
  // offset is not yet known (by its speed times the offset): the farther
  // mover must have been followed at its depth, apart from the nearer,
  // over the band its pair was borne out in.
  const int far = 1 - nearer;
  const double band = reldisp::kExtremityBand;
  const double far_edge = far == 0 ? o.left.x0 : o.left.x1;
  double far_width = 0.0;
  if (!f.tracker.mover_known_at(far == 0 ? far_edge : far_edge - band,
                                far == 0 ? far_edge + band : far_edge, d[far],
                                d[nearer], far_width))
    return false;
  // Where the nearer mover's strips end, or where they do not tell, as wide
  // as the farther mover was followed.
  double cut =
      f.depth_check.reach(reldisp::box_region(o.left), nearer, d[nearer]);
  if (!std::isfinite(cut))
    cut = far == 0 ? far_edge + far_width : far_edge - far_width;
  if (cut <= o.left.x0 || cut >= o.left.x1) return false;
  farther = o;
  if (nearer == 0)
    cut_in_two(f.params, width, cut, o, farther);
  else
    cut_in_two(f.params, width, cut, farther, o);
  return true;
}

// An object whose two pairs both stand, too far apart for one mover, that
// the strips could not cut in two (divide_side_by_side: depths too close
// for them, 6.8 and 8.9 px for the crowd's walkers at 6.5 and 5 m), where
// the left view's region shows no motion across a few columns between
// them and the strips bear out both pairs: two movers that growing the
// moving blocks joined across the gap, cut in it.  Not on pairs the strips
// say nothing of, as split_farther_mover.  The caller has asked
// pairs_part() and pairs_borne(), once for both.
bool divide_at_gap(ObjectFinding &f, const reldisp::RegionMatch &m, int width,
                   ReldispObject &o, ReldispObject &right_one) {
  double gap_x0, gap_x1;
  if (!f.depth_check.gap(m.left, o.left.x0, o.left.x1, gap_x0, gap_x1) ||
      gap_x0 <= o.left.x0 || gap_x1 >= o.left.x1)
    return false;
  right_one = o;
  cut_in_two(f.params, width, gap_x0, o, right_one, gap_x1);
  return true;
}

// An object whose two pairs stand too far apart for one mover, and which
// the strips could not cut in two, is two movers in one region (a near
// walker in front of a far one): their mean is a depth where nothing is.
// The nearer pair stands, the near mover's own edge, since a mover in
// front hides the one behind and not the other way round.  Unless the
// strips inward of it do not bear it out, or fit the farther one's
// disparity better (compared within 3 px each: at 74.9 px a pair's
// agreement takes in 64 too): then the farther one on the same terms, or
// neither.  One view's region may reach beyond the other's (the vtest
// footage with unequal views: 61.5 px beside 48.0 in frame 92, a flatter
// view's shorter tail 74.9 beside 64.0 in frame 333).
void keep_nearer_mover(ObjectFinding &f, int width, ReldispObject &o) {
  using Support = reldisp::DepthCheck::Support;
  if (!pairs_part(o)) return;
  const int nearer = o.leftmost_disparity < o.rightmost_disparity ? 1 : 0;
  int kept = nearer;
  if (pair_support(f, o, nearer) != Support::kBorne ||
      strips_show_other(f, o, nearer))
    kept = pair_support(f, o, 1 - nearer) == Support::kBorne &&
                   !strips_show_other(f, o, 1 - nearer)
               ? 1 - nearer
               : -1;
  o.leftmost_valid = kept == 0;
  o.rightmost_valid = kept == 1;
  reldisp::measure_pairs(f.params, width, o);
}

// An object left with one valid pair, whose region holds more than that
// mover (the figures behind a near walker, a neighbour it touches), is
// trimmed to the columns the strips show at its pair's depth: its box is
// the mover's, not the region's.  The other side's extremities, not a
// pair, become the cut.
void trim_to_reach(ObjectFinding &f, ReldispObject &o) {
  if (o.leftmost_valid == o.rightmost_valid) return;
  const int side = o.leftmost_valid ? 0 : 1;
  const double d = side == 0 ? o.leftmost_disparity : o.rightmost_disparity;
  const double cut = f.depth_check.reach(reldisp::box_region(o.left), side, d);
  if (!std::isfinite(cut) || cut <= o.left.x0 || cut >= o.left.x1) return;
  if (side == 0) {
    o.left.x1 = cut;
    o.right.x1 = cut - d;
    o.rightmost_disparity = d;
    end_side(o, 1, 0);
  } else {
    o.left.x0 = cut;
    o.right.x0 = cut - d;
    o.leftmost_disparity = d;
    end_side(o, 0, 0);
  }
}

// An object too doubtful to report a distance for (below min_confidence):
// still listed, with its boxes and raw pair disparities, but not valid.
void withhold_if_doubtful(const ReldispParams &p, int width, double evidence,
                          ReldispObject &o) {
  if (!o.valid || confident(p, o, evidence)) return;
  reldisp::refuse_pairs(p, width, o);
}

// Matched with an offset that the estimate puts beyond vertical_tolerance
// (estimate_vertical_offset off), the views are compared on rows that are
// not each other's: movers found inside regions and objects cut at the top
// and bottom, which the rows do not refuse, read other things' extremities
// (the walker with the right view 20 px lower: 104 of 372 pairs over 20 s
// more than 5 px off).  None stands.
void refuse_on_other_rows(ObjectFinding &f, int width, ReldispObject *objects,
                          uint32_t n) {
  const ReldispParams &p = f.params;
  double estimate = 0.0;
  if (!f.tracker.vertical_offset_estimate(estimate) ||
      std::fabs(estimate - p.vertical_offset) <= p.vertical_tolerance)
    return;
  for (uint32_t k = 0; k < n; k++) reldisp::refuse_pairs(p, width, objects[k]);
}

}  // namespace

void find_objects(ObjectFinding &f, int width, int64_t timestamp,
                  const reldisp::ExposureTimes &times,
                  const reldisp::StereoViews *views, ReldispResult *result) {
  const ReldispParams &p = f.params;
  int pieces_left[RELDISP_MAX_OBJECTS] = {0};
  int pieces_right[RELDISP_MAX_OBJECTS] = {0};
  double evidence[RELDISP_MAX_OBJECTS] = {0.0};
  for (int c = 0; c < 2; c++) {
    const std::vector<ReldispRegion> &regions = f.regions[c];
    result->n_regions[c] = static_cast<uint32_t>(regions.size());
    for (size_t i = 0; i < regions.size(); i++)
      result->regions[c][i] = regions[i];
  }
  uint32_t n = 0;
  // Views exposed apart in time disagree at the extremities by the
  // movers' own motion until the tracker brings them to one instant:
  // their extremity pairs are not held against each other.
  const reldisp::StereoViews *together = nullptr;
  if (!p.separate_objects) {
    // The paper's method: all of a camera's motion is one object.
    const ReldispCameraMotion &l = result->cameras[RELDISP_CAMERA_LEFT];
    const ReldispCameraMotion &r = result->cameras[RELDISP_CAMERA_RIGHT];
    if (l.motion && r.motion) {
      ReldispObject &o = result->objects[n];
      fill_object(p, width, l, r, o);
      // Nothing was matched or compared: the pairs' agreement alone.
      evidence[n++] = reldisp::confirm_extremity_pairs(p, width, nullptr, o);
      o.left_region = o.right_region = 0;
      for (int c = 0; c < 2; c++)
        for (uint32_t i = 0; i < result->n_regions[c]; i++)
          result->regions[c][i].object = 0;
    }
  } else {
    double skews[2];
    f.tracker.skews(p, times, skews);
    const double skew = std::max(std::fabs(skews[0]), std::fabs(skews[1]));
    const auto matches = reldisp::match_regions(
        p, width, result->regions[0], static_cast<int>(result->n_regions[0]),
        result->regions[1], static_cast<int>(result->n_regions[1]), views,
        skew);
    if (skew <= kTogetherSkew) together = views;
    if (together) prepare_depth_check(f, *together, width, result);
    for (const reldisp::RegionMatch &m : matches) {
      if (n >= RELDISP_MAX_OBJECTS) break;
      const uint32_t first = n;
      ReldispObject &o = result->objects[n++];
      fill_object(p, width, region_motion(result->cameras[0], m.left),
                  region_motion(result->cameras[1], m.right), o);
      keep_edge_only(p, width, m, o);
      bool pictures_refute[2] = {false, false};
      // Before the pictures judge them: they may refuse one of two.
      const bool two_pairs = two_pairs_inside(o);
      evidence[n - 1] =
          m.quality * reldisp::confirm_extremity_pairs(p, width, together, o,
                                                       &pictures_refute);
      // The pictures are matched where a pair is in doubt: little evidence
      // for it, or regions joined into one object.
      const bool doubtful = evidence[n - 1] < kDoubtfulEvidence ||
                            m.left_count > 1 || m.right_count > 1;
      if (together && doubtful)
        refuse_contradicted_pairs(f, m, width, o, pictures_refute);
      if (together && two_pairs && o.leftmost_valid != o.rightmost_valid)
        refuse_unborne_pair(f, width, o);
      o.left_region = m.left_first;
      o.right_region = m.right_first;
      pieces_left[n - 1] = m.left_count;
      pieces_right[n - 1] = m.right_count;
      if (together && n < RELDISP_MAX_OBJECTS &&
          divide_side_by_side(f, m, width, o, result->objects[n])) {
        // The regions name the left one of the two.
        evidence[n] = evidence[n - 1];
        pieces_left[n] = pieces_right[n] = 0;
        n++;
      } else if (together && n < RELDISP_MAX_OBJECTS && pairs_part(o) &&
                 pairs_borne(f, o) &&
                 (divide_at_gap(f, m, width, o, result->objects[n]) ||
                  split_farther_mover(f, width, o, result->objects[n]))) {
        evidence[n] = evidence[n - 1];
        pieces_left[n] = pieces_right[n] = 0;
        n++;
      }
      if (together && !settled(o, evidence[first], m)) {
        const int added = add_movers_inside(
            f, m, width, *together, result->objects + first, evidence + first,
            static_cast<int>(n - first), result->objects + n, evidence + n,
            static_cast<int>(RELDISP_MAX_OBJECTS - n));
        for (int k = 0; k < added; k++)
          pieces_left[n + k] = pieces_right[n + k] = 0;
        n += added;
      }
    }
    // A region matched with nothing (the movers behind a near one fall
    // into the two views' regions differently) may still hold movers the
    // strips find at their own depths.
    if (together)
      for (int i = 0; i < static_cast<int>(result->n_regions[0]); i++) {
        if (n >= RELDISP_MAX_OBJECTS) break;
        const bool matched =
            std::any_of(matches.begin(), matches.end(), [i](const auto &m) {
              return i >= m.left_first && i < m.left_first + m.left_count;
            });
        if (matched) continue;
        reldisp::RegionMatch alone{};
        alone.left_first = i;
        alone.left = alone.right = result->regions[0][i];
        alone.quality = kUnmatchedQuality;
        ReldispObject nothing;
        fill_object(p, width, region_motion(result->cameras[0], alone.left),
                    region_motion(result->cameras[1], alone.left), nothing);
        nothing.leftmost_valid = nothing.rightmost_valid = 0;
        const int added =
            add_movers_inside(f, alone, width, *together, &nothing, nullptr, 1,
                              result->objects + n, evidence + n,
                              static_cast<int>(RELDISP_MAX_OBJECTS - n));
        for (int k = 0; k < added; k++, n++) {
          result->objects[n].left_region = i;
          result->objects[n].right_region = -1;
          // The region names the first of them.
          pieces_left[n] = k == 0;
          pieces_right[n] = 0;
        }
      }
  }
  refuse_on_other_rows(f, width, result->objects, n);
  bool doubtful[RELDISP_MAX_OBJECTS];
  for (uint32_t k = 0; k < n; k++) {
    doubtful[k] = evidence[k] < kDoubtfulEvidence;
    // Withheld before the tracker sees it, so that no track follows it.
    withhold_if_doubtful(p, width, evidence[k], result->objects[k]);
  }
  result->skew_ns =
      f.tracker.update(p, width, timestamp, times, result->objects, doubtful, n,
                       result->alignment);
  // The pairs are final once the timing correction has refused its own.
  // The tracker's own refusals may bring an object below the line.
  for (uint32_t k = 0; k < n; k++) {
    ReldispObject &o = result->objects[k];
    // Only now: the time offset is estimated from both pairs, which, while
    // it is not known, disagree by a mover's own speeds.
    if (together) {
      keep_nearer_mover(f, width, o);
      trim_to_reach(f, o);
    }
    withhold_if_doubtful(p, width, evidence[k], o);
    o.confidence = reldisp::confidence_of(o, evidence[k]);
  }
  const uint32_t found = n;
  n = f.tracker.hold(p, width, result->objects, n, RELDISP_MAX_OBJECTS);
  for (uint32_t k = found; k < n; k++) pieces_left[k] = pieces_right[k] = 0;
  // Nearest valid first; the pieces follow their objects.
  int order[RELDISP_MAX_OBJECTS];
  for (uint32_t k = 0; k < n; k++) order[k] = static_cast<int>(k);
  std::stable_sort(order, order + n, [result](int x, int y) {
    const ReldispObject &a = result->objects[x], &b = result->objects[y];
    if (a.valid != b.valid) return a.valid > b.valid;
    return a.disparity > b.disparity;
  });
  ReldispObject sorted[RELDISP_MAX_OBJECTS];
  for (uint32_t k = 0; k < n; k++) sorted[k] = result->objects[order[k]];
  n = std::min<uint32_t>(n, static_cast<uint32_t>(p.max_objects));
  result->n_objects = n;
  for (uint32_t k = 0; k < n; k++) {
    result->objects[k] = sorted[k];
    if (!p.separate_objects) continue;
    const ReldispObject &o = result->objects[k];
    for (int i = 0; i < pieces_left[order[k]]; i++)
      result->regions[0][o.left_region + i].object = static_cast<int>(k);
    for (int i = 0; i < pieces_right[order[k]]; i++)
      result->regions[1][o.right_region + i].object = static_cast<int>(k);
  }
  for (uint32_t k = n; k < RELDISP_MAX_OBJECTS; k++)
    std::memset(&result->objects[k], 0, sizeof(result->objects[k]));
}

}  // namespace reldisp
