// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Whether the pictures bear out an extremity pair's disparity where the
// mover is: a few column strips inward of each extremity are matched in
// the other camera's picture (a coarse block match on the moving pixels,
// near the pair's disparity).  A pair that every strip matches better at
// another disparity is not one edge seen twice: two movers' edges, or a
// region joined across movers at other depths.

#pragma once

#include <cstdint>
#include <vector>

#include "patch-agreement.hpp"
#include "reldisp-core.h"

namespace reldisp {

// The disparities searched (px, left x - right x, picture coordinates) and
// the rows' offset between the views (left y - right y).
struct DepthSearch {
  double min_disparity, max_disparity;
  double vertical_offset;
};

class DepthCheck {
 public:
  // The frame's views, kept by pointer: contradicts() reads them, so they
  // must outlive its calls.  Once a frame: the samples read are kept until
  // the next call.  thresholds: each camera's on the filtered difference
  // (grey levels).
  void prepare(const StereoViews &views, const double (&thresholds)[2],
               const DepthSearch &search);

  // Whether camera's region, inward of its extremity (side 0: the
  // left-most, 1: the right-most), matches the other view clearly better
  // at another disparity than at this one (px) in every strip that tells.
  bool contradicts(int camera, int side, const ReldispRegion &region,
                   double disparity);

  // What camera's region, inward of its extremity (side 0: the left-most,
  // 1: the right-most), says of a pair at this disparity (px): borne out
  // where a strip that tells matches the other view clearly better at it
  // than at any other; doubted where strips tell and none does (a texture
  // that repeats fits as well a period away, and contradicts nothing);
  // untold where no strip has the moving samples to tell.
  enum class Support { kUntold, kDoubted, kBorne };
  Support support(int camera, int side, const ReldispRegion &region,
                  double disparity);

  // Which of two disparities (px) camera's region, inward of its
  // extremity on side, matches the other view clearly better at, each
  // within a reduced px and a half (finer than a pair's agreement, which
  // at large disparities takes in both): +1 the first, -1 the second, 0
  // neither, as most strips that tell have it.
  int prefers(int camera, int side, const ReldispRegion &region, double first,
              double second);

  // Where the left view's region, whose left-most pair is at
  // left_disparity and right-most at right_disparity (px, too far apart
  // for one mover: two movers side by side), passes from the one to the
  // other: a column (px), or NaN when the strips do not show both.
  double divide(const ReldispRegion &region, double left_disparity,
                double right_disparity);

  // Where the left view's region shows no motion across at least a few
  // columns between columns x0 and x1 (px): the widest such gap, from
  // gap_x0 to gap_x1 (px); false when there is none.  Two movers side by
  // side that growing the moving blocks joined across the gap.
  bool gap(const ReldispRegion &region, double x0, double x1, double &gap_x0,
           double &gap_x1);

  // How far the mover whose extremity pair on side (0: the left-most, 1:
  // the right-most) of the left view's region is at this disparity (px)
  // reaches into it: the column where the strips pass from that depth to
  // others, or NaN when they do not show both (the region may all be
  // that mover).
  double reach(const ReldispRegion &region, int side, double disparity);

  // The movers the left view's region holds at one disparity each, as
  // its strips show them across at least least_strips of them: their
  // columns (px), and their disparities as the strips see them (px, to a
  // reduced px).  Beyond x0 and x1 their edges may lie as far as outer0
  // and outer1, over strips that tell nothing.  Left to right.
  struct Run {
    double x0, x1, disparity;
    int strips;
    double outer0, outer1;
  };
  std::vector<Run> runs(const ReldispRegion &region, int least_strips);

 private:
  // Camera's coarse samples of reduced row y, read this frame at least
  // over columns [x0, x1): each the mean of a few pixels (bits 0-7) and
  // whether they move (bit 8).  Indexed by column.
  const uint16_t *sample_row(int camera, int y, int x0, int x1);
  void read_chunk(int camera, int y, int chunk);
  // A region's box in reduced px, inside the picture.
  struct Box {
    int x0, x1, y0, y1;
  };
  Box reduced_box(const ReldispRegion &g) const;
  // Whether a frame's views are prepared and wide enough for a strip.
  bool ready() const;
  // Every how many rows a strip of box is sampled so that at most
  // most_rows are: a tall box costs no more rows than a short one
  // (depth-check.cpp: kMostCutRows for divide, reach and runs,
  // kMostSparseRows for runs' strips with too few moving samples).
  static int row_step(const Box &box, int most_rows);
  // The costs (costs_[i] for disparity k0 + i, reduced px) of camera's
  // strip of reduced columns [a, a + kStripColumns) over every row_step-th
  // row of box against the other view; returns the moving samples they
  // sum.
  int strip_costs(int camera, int a, const Box &box, int k0, int k1,
                  int row_step);
  uint32_t least_cost(int k0, double d, double allowed, bool near) const;
  // Calls telling() for each of the kInwardStrips strips of camera's box
  // inward of its extremity on side (0: the left-most, 1: the right-most)
  // with the moving samples to tell, its costs in costs_ over [k0, k1],
  // until telling() returns true.
  template <typename Telling>
  void each_inward_strip(int camera, int side, const Box &box, int k0, int k1,
                         Telling &&telling);
  // The disparities [k0, k1] (reduced px) searched for [lo, hi], within
  // the search range; false when none is.
  bool search_window(double lo, double hi, int &k0, int &k1) const;

  const StereoViews *views_ = nullptr;
  double thresholds_[2] = {0.0, 0.0};
  int scale_ = 2;
  int width_ = 0, height_ = 0;  // reduced
  int row_offset_ = 0;  // reduced rows: right row = left row - row_offset_
  int min_d_ = 0, max_d_ = 0;  // reduced px
  // Per camera, the samples, and for each row's chunks of them the frame
  // they were read in (depth-check.cpp).
  std::vector<uint16_t> samples_[2];
  std::vector<uint32_t> chunk_frame_[2];
  int chunks_per_row_ = 0;
  uint32_t frame_ = 0;
  std::vector<int> other_luma_;
  std::vector<int> other_mismatch_;
  std::vector<uint32_t> costs_;
};

}  // namespace reldisp
