// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Long thin movers that cross the picture (a barrier tape fluttering, a
// swinging cable, a horizontal edge of a passing bus far behind), told apart
// from the movers they pass, so that growing the moving blocks does not join
// every mover they touch into one region.

#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace reldisp {

// Thickest a band may be in a column of blocks.
constexpr int kBandThickness = 6;

class ThinBands {
 public:
  // Finds the bands among moving (blocks_x x blocks_y bits, words per row,
  // bit x of a row in word x / 64) and returns whether there are any; their
  // blocks are then bands().  A band is a chain of moving pieces at most
  // kBandThickness blocks tall in each column, joined along its rows across
  // short gaps and across movers it passes in front of or behind, and
  // spanning a good part of the picture's width, that comes within reach
  // blocks of another mover.
  bool find(const uint64_t *moving, int blocks_x, int blocks_y, int words,
            int reach);
  const std::vector<uint64_t> &bands() const { return band_bits_; }

 private:
  struct Piece {
    int x0, y0, x1, y1;  // blocks, [x0, x1) x [y0, y1)
    int blocks;
    int chain;
    // Block (x, y) joins the piece: its box grows to hold it.
    void add_block(int x, int y) {
      x0 = std::min(x0, x);
      x1 = std::max(x1, x + 1);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y + 1);
      blocks++;
    }
  };
  bool moving_at(int x, int y) const;
  // Marks the moving blocks thin in their columns; false when too few
  // columns have any for a band.
  bool mark_thin_columns();
  double least_span() const;  // blocks
  void collect_pieces();
  // Whether a piece runs along rows as a band's does.
  bool flat(const Piece &p) const;
  // Cuts out of each piece too tall to be a band's the stretches of its
  // columns that are as thin as a band together (a tape where it touches
  // the outline of a head it passes), as pieces of their own.
  void split_tall_pieces();
  void chain_pieces();
  // Whether any block of [x0, x1) x [y0, y1) moves.
  bool moves_in(int x0, int x1, int y0, int y1) const;
  int chain_root(int i);
  // A mover: moving blocks outside the candidate chains, joined within
  // reach; its width (blocks) and columns [x0, x1).  Of several, the
  // widest's width and the columns of all.
  struct Movers {
    int widest, x0, x1;
  };
  // Finds the movers within reach of the candidate chains.
  void find_movers(const std::vector<uint8_t> &candidate, int reach);
  // The movers within reach of chain's blocks (widest 0 for none).
  Movers movers_beside(int chain, int reach);

  const uint64_t *moving_ = nullptr;
  int blocks_x_ = 0, blocks_y_ = 0, words_ = 0;
  // Bit rows as the moving blocks are: their runs along columns, the long
  // ones, the thin blocks, and the columns with any.
  std::vector<uint64_t> runs_, long_, thin_bits_, columns_, unvisited_;
  std::vector<int> piece_of_;   // per block: its piece, or -1
  std::vector<int> thin_list_;  // the thin blocks, row by row
  std::vector<int> stack_;
  // Bit rows: moving blocks not in a candidate, and those grown.
  std::vector<uint64_t> others_, grown_, row_bits_;
  struct MoverRun {
    int x0, x1;  // grown blocks [x0, x1) of a row
    int parent;  // once found: the mover it belongs to
  };
  std::vector<MoverRun> mover_runs_;
  std::vector<int> row_start_;  // per row: its first run; then the end
  std::vector<Movers> movers_;  // per run that names a mover
  std::vector<uint8_t> touched_;
  std::vector<Piece> pieces_;
  // The chains' blocks (per piece's chain root) lying where the bands
  // were remembered.
  std::vector<int> held_blocks();
  // This frame's proven bands (per piece's chain root), grown a little
  // along columns, for the next frames.
  void remember_bands(const std::vector<uint8_t> &proven);
  std::vector<uint64_t> band_bits_;
  std::vector<uint64_t> remembered_;
  int frames_unseen_ = 0;
};

}  // namespace reldisp
