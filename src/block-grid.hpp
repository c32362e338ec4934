// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The coarse pass and what is made of it: which 4x4 blocks of a frame move
// (their summed |difference| against the reference is above a limit), kept
// as bits, 64 blocks to a word; the blocks grown and joined into connected
// components; and the moving-block area inside a pixel rectangle.

#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "frame-pair.hpp"
#include "motion-kernels.hpp"
#include "thin-bands.hpp"

namespace reldisp {

// Side of the coarse pass's blocks, in pixels.
constexpr int kBlockSize = 4;

// The label of a block that belongs to no component.
constexpr uint16_t kNoLabel = 0xffff;

// A connected set of grown moving blocks: its box in blocks, [x0, x1) x
// [y0, y1), the box of the moving blocks themselves inside it, and how many
// blocks move.  A band (ThinBands) is a component of its own blocks, not
// grown, and is not a mover to measure: it only keeps its pixels out of the
// movers' boxes.
struct BlockComponent {
  int x0, y0, x1, y1;
  int active_x0, active_y0, active_x1, active_y1;
  int moving_blocks;
  bool band = false;
  // Whether its moving blocks reach a side where it was divided from
  // another mover (block-division.cpp): what ends there is the division,
  // not the mover, as at a border of the picture.
  bool divided_left = false, divided_right = false;
  void take_in(const BlockComponent &o);
};

// Where a component is divided (block-division.cpp): the columns at which
// its parts begin, and the columns [x0, x1) of the thin movers passing it,
// which are parts of their own that are not measured, as bands are not.
struct ComponentDivision {
  std::vector<int> cuts;
  std::vector<std::pair<int, int>> passing;
};

class BlockGrid {
 public:
  // Marks the blocks of pair that move: block sums of |cur - ref * gain|
  // above block_threshold per pixel.  When copy is not null, cur is copied
  // into it (width x height, packed) on the way, at about the cost of the
  // copy.
  void mark_moving(const FramePair &pair, uint16_t gain_q8,
                   double block_threshold, uint8_t *copy);

  // Grows the moving blocks by merge_blocks (joining the parts of one
  // mover), and makes the connected components of what is grown; those
  // that share columns are one region where their boxes overlap or touch,
  // or where one is too little to be a mover of its own (and not a flat
  // piece above the other), never with a long thin one.  Bands crossing the
  // picture are set apart first, so that they join nothing, and come last as
  // one band component.  With single_region everything is one.
  void find_components(int merge_blocks, bool single_region);

  const std::vector<BlockComponent> &components() const { return components_; }
  // The band blocks of the last find_components(), kBlockSize px square.
  BandBlocks band_blocks() const;
  int blocks_x() const { return blocks_x_; }
  int blocks_y() const { return blocks_y_; }

  // labels[by * blocks_x + bx]: the component of each block (kNoLabel for
  // none, kNoLabel - 1 for any beyond it).
  void label_blocks(std::vector<uint16_t> &labels) const;

  // The area of every component's moving blocks in the pixel box
  // [x0, x1) x [y0, y1) given as {x0, x1, y0, y1}.
  uint64_t moving_block_area(const int (&rect)[4]) const;
  // The same for component label's moving blocks only, in each of n_rects
  // (at most two) boxes, in one walk over its runs.
  void moving_block_areas(int label, const int (*rects)[4], int n_rects,
                          uint64_t *areas) const;

  // How many columns of [x0, x1) hold no moving block of a mover on rows
  // [y0, y1) (clipped to the grid).
  int clear_columns(int x0, int x1, int y0, int y1) const;
  // How many rows the moving blocks of the movers in columns [x0, x1) span.
  int moving_rows(int x0, int x1) const;

 private:
  struct Run {
    int y, x0, x1;  // [x0, x1) in blocks
    int parent;
  };
  const uint64_t *moving_row(int by) const {
    return moving_bits_.data() + static_cast<size_t>(by) * block_words_;
  }
  // The moving blocks of the movers: all but the bands'.
  const uint64_t *mover_row(int by) const {
    return (has_bands_ ? mover_bits_.data() : moving_bits_.data()) +
           static_cast<size_t>(by) * block_words_;
  }
  // The fewest moving blocks a mover of its own has at this grid's width.
  int least_mover_blocks() const;
  // A run's grown blocks and its moving blocks as a component of its own.
  BlockComponent run_piece(const Run &run) const;
  // Divides the components that hold several movers side by side, or a
  // mover and a long thin one passing it, along columns; in place, the
  // runs relabelled (block-division.cpp).
  void divide_components();
  // Per column [x0, x0 + width) of the runs runs[0, n_runs) (row by row):
  // its moving blocks, and the first and one past the last row they lie on
  // (blocks_y and 0 for none).
  void column_profile(const int *runs, int n_runs, int x0, int width,
                      std::vector<int> &count, std::vector<int> &top,
                      std::vector<int> &bottom);
  // Splits component c along columns: its runs runs_of[begin, end) and
  // the parts they make.
  void split_component(int c, const ComponentDivision &division,
                       const std::vector<int> &runs_of, int begin, int end);
  // Joins the components that are one mover into regions, in place, and
  // relabels the runs.
  void join_movers();
  // The band blocks as runs of a component of their own, after the others.
  void add_band_component();

  const kernels::Table &kernels_ = kernels::best_kernels();
  int blocks_x_ = 0;
  int blocks_y_ = 0;
  int block_words_ = 0;  // 64-bit words per row of blocks
  // The moving blocks as bits, 64 to a word, a row of blocks at a time.
  std::vector<uint64_t> moving_bits_;
  std::vector<uint8_t> row_moves_;  // per block row: any block moves
  ThinBands bands_;
  bool has_bands_ = false;
  std::vector<uint64_t> mover_bits_;  // moving_bits_ less the bands
  // The moving blocks grown along rows and columns; scratch for the
  // growing.
  std::vector<uint64_t> row_bits_;
  std::vector<uint64_t> grown_bits_;
  std::vector<uint64_t> shift_scratch_;
  std::vector<Run> runs_;
  std::vector<int> run_component_;
  std::vector<int> scratch_index_;
  std::vector<int> scratch_merge_;
  std::vector<int> scratch_renumber_;
  // divide_components()'s: the runs grouped by component, the column
  // profile and the bit planes it is counted in.
  struct DivisionScratch {
    std::vector<int> first, runs_of, next;
    std::vector<int> count, top, bottom;
    std::vector<uint64_t> planes;
  };
  DivisionScratch division_scratch_;
  std::vector<BlockComponent> components_;
};

}  // namespace reldisp
