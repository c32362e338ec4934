// SPDX-License-Identifier: LGPL-2.1-or-later

#include "thin-bands.hpp"

#include <algorithm>
#include <cstddef>

#include "bit-rows.hpp"

namespace reldisp {

namespace {

// Moving blocks this far apart along a column are one run in it (a tape's
// two edges with its flat middle between).
constexpr int kColumnGap = 1;
// Pieces this far apart along a row are one piece (stripes, the gaps of a
// ripple).
constexpr int kRowGap = 3;
// Pieces this much apart along a row, or apart by movers they pass, join a
// chain when their rows meet within kChainRows; pieces shorter than
// kShortestPiece join none.
constexpr int kChainGap = 12;
constexpr int kChainRows = 2;
constexpr int kShortestPiece = 3;
// How far past a piece's end a mover that takes its rows over may begin:
// as far as a gap the band may hardly move across, since beside a head it
// passes a tape often lies flat for a stretch.
constexpr int kEndReach = kChainGap;
// A chain is a band when it spans kBandSpan of the picture's width and
// kBandLeast blocks (256 px) at least, since the edge of a hand close to a
// small camera spans as much of its picture; when its own pieces cover
// kBandCover of its span; when none of its pieces is more than kBandRipple
// times the thickest band tall (a ripple, a sag); and when it is
// kBandElongation times longer than its tallest piece.
constexpr double kBandSpan = 0.4;
constexpr double kBandLeast = 64;
constexpr double kBandCover = 0.5;
constexpr int kBandRipple = 3;
constexpr int kBandElongation = 8;
// ... and when it passes movers: it spans kBandOverMovers times the widest
// mover it touches, that mover being kBandMoverLeast of the picture's width
// at least (narrower are specks); and it runs on kBandPast of the width
// beyond the movers it touches on one side at least, or crosses the
// picture (comes within kBandBeyond of both sides).
constexpr double kBandOverMovers = 1.5;
constexpr double kBandMoverLeast = 0.08;
constexpr double kBandPast = 0.2;
constexpr double kBandBeyond = 0.1;
// A chain this much of whose blocks lie where a band was within the last
// kBandMemory frames is that band.
constexpr double kBandHeld = 0.5;
constexpr int kBandMemory = 15;
// Grids this wide in blocks (640 px) are the scale kBandThickness is for;
// below it a band is never thinner than kThinnestBand.
constexpr int kReferenceBlocks = 160;
constexpr int kThinnestBand = 3;

// The thickest a band may be in a grid blocks_x wide: a band is as many
// blocks tall at any picture size as a thing of its size is, and
// kBandThickness is for kReferenceBlocks.
int thickest_band(int blocks_x) {
  return std::max(
      kThinnestBand,
      (kBandThickness * blocks_x + kReferenceBlocks / 2) / kReferenceBlocks);
}

}  // namespace

double ThinBands::least_span() const {
  return std::max(kBandSpan * blocks_x_, kBandLeast);
}

bool ThinBands::moving_at(int x, int y) const {
  return (moving_[static_cast<size_t>(y) * words_ + x / 64] >> (x % 64)) & 1;
}

bool ThinBands::mark_thin_columns() {
  const int bx = blocks_x_, by = blocks_y_, nw = words_;
  const int thickest = thickest_band(bx);
  static_assert(kColumnGap == 1, "the runs below bridge gaps of one block");
  const size_t grid_words = static_cast<size_t>(by) * nw;
  auto row = [nw](std::vector<uint64_t> &v, int y) {
    return v.data() + static_cast<size_t>(y) * nw;
  };
  // Runs along columns as bits, a row of blocks at a time: runs[y] with
  // one-block gaps closed, then the blocks of runs longer than thickest
  // (where thickest + 1 rows in a row are set).
  runs_.resize(grid_words);
  for (int y = 0; y < by; y++) {
    const uint64_t *m = moving_ + static_cast<size_t>(y) * nw;
    const uint64_t *above = y > 0 ? m - nw : nullptr;
    const uint64_t *below = y + 1 < by ? m + nw : nullptr;
    for (int i = 0; i < nw; i++)
      row(runs_, y)[i] = m[i] | (above && below ? above[i] & below[i] : 0);
  }
  long_.assign(grid_words, 0);
  for (int y = 0; y + thickest < by; y++)
    for (int i = 0; i < nw; i++) {
      uint64_t all = ~uint64_t{0};
      for (int k = 0; k <= thickest && all; k++) all &= row(runs_, y + k)[i];
      if (!all) continue;
      for (int k = 0; k <= thickest; k++) row(long_, y + k)[i] |= all;
    }
  // Thin moving blocks; too few columns of them for a band is a quick
  // answer.
  thin_bits_.resize(grid_words);
  std::vector<uint64_t> &columns = columns_;
  columns.assign(nw, 0);
  for (int y = 0; y < by; y++)
    for (int i = 0; i < nw; i++) {
      const uint64_t thin =
          moving_[static_cast<size_t>(y) * nw + i] & ~row(long_, y)[i];
      row(thin_bits_, y)[i] = thin;
      // Counted where three in a row are thin: specks of noise are thin
      // too, and a band is not made of them.
      columns[i] |= thin & thin << 1 & thin >> 1;
    }
  int thin_columns = 0;
  for (uint64_t w : columns) thin_columns += popcount(w);
  if (thin_columns < kBandCover * least_span()) return false;
  // Per block from here on; only what the last frame set is cleared.
  const size_t cells = static_cast<size_t>(bx) * by;
  if (piece_of_.size() != cells)
    piece_of_.assign(cells, -1);
  else
    for (int i : thin_list_) piece_of_[i] = -1;
  thin_list_.clear();
  for (int y = 0; y < by; y++)
    for (int i = 0; i < nw; i++)
      for (uint64_t w = row(thin_bits_, y)[i]; w; w &= w - 1)
        thin_list_.push_back(y * bx + i * 64 + __builtin_ctzll(w));
  return true;
}

void ThinBands::collect_pieces() {
  const int bx = blocks_x_, by = blocks_y_, nw = words_;
  pieces_.clear();
  // The thin blocks no piece has yet, as bit rows.
  unvisited_ = thin_bits_;
  auto take = [&](int y, int x0, int x1, int id) {
    uint64_t *row = unvisited_.data() + static_cast<size_t>(y) * nw;
    for (int i = x0 / 64; i * 64 < x1; i++) {
      uint64_t w = row[i] & columns_in_word(i, x0, x1);
      row[i] &= ~w;
      for (; w; w &= w - 1) {
        const int block = y * bx + i * 64 + __builtin_ctzll(w);
        piece_of_[block] = id;
        stack_.push_back(block);
      }
    }
  };
  for (const int seed : thin_list_) {
    if (piece_of_[seed] >= 0) continue;
    const int x0 = seed % bx, y0 = seed / bx;
    const int id = static_cast<int>(pieces_.size());
    Piece p{x0, y0, x0 + 1, y0 + 1, 0, id};
    stack_.clear();
    take(y0, x0, x0 + 1, id);
    while (!stack_.empty()) {
      const int i = stack_.back();
      stack_.pop_back();
      const int x = i % bx, y = i / bx;
      p.add_block(x, y);
      for (int ny = std::max(0, y - 1); ny <= std::min(by - 1, y + 1); ny++)
        take(ny, std::max(0, x - kRowGap), std::min(bx, x + kRowGap + 1), id);
    }
    pieces_.push_back(p);
  }
}

bool ThinBands::moves_in(int x0, int x1, int y0, int y1) const {
  x0 = std::max(0, x0);
  x1 = std::min(blocks_x_, x1);
  y0 = std::max(0, y0);
  y1 = std::min(blocks_y_, y1);
  for (int y = y0; y < y1; y++)
    for (int x = x0; x < x1; x++)
      if (moving_at(x, y)) return true;
  return false;
}

int ThinBands::chain_root(int i) {
  while (pieces_[i].chain != i) {
    pieces_[i].chain = pieces_[pieces_[i].chain].chain;
    i = pieces_[i].chain;
  }
  return i;
}

// A piece of a band runs along rows; an outline's slope, a blob of thin
// pieces or a speck does not.
bool ThinBands::flat(const Piece &p) const {
  const int flattest = kBandRipple * thickest_band(blocks_x_);
  return p.x1 - p.x0 >= kShortestPiece &&
         p.y1 - p.y0 <= std::min(flattest, p.x1 - p.x0);
}

void ThinBands::split_tall_pieces() {
  const int bx = blocks_x_;
  const int thickest = thickest_band(bx);
  // Per column of each tall piece: the rows its blocks reach.
  struct Reach {
    int top = 1 << 30, bottom = -1;
  };
  const int n = static_cast<int>(pieces_.size());
  std::vector<int> first_column(n, -1);
  int columns = 0;
  for (int i = 0; i < n; i++) {
    const Piece &p = pieces_[i];
    if (flat(p) || p.x1 - p.x0 < kShortestPiece) continue;
    first_column[i] = columns;
    columns += p.x1 - p.x0;
  }
  if (!columns) return;
  std::vector<Reach> reach(columns);
  for (const int block : thin_list_) {
    const int i = piece_of_[block];
    if (first_column[i] < 0) continue;
    Reach &r = reach[first_column[i] + block % bx - pieces_[i].x0];
    r.top = std::min(r.top, block / bx);
    r.bottom = std::max(r.bottom, block / bx);
  }
  // Stretches of columns that stay within a band's thickness together;
  // the tall piece's blocks in them become a piece of their own.
  std::vector<int> split_of(columns, -1);
  bool any = false;
  for (int i = 0; i < n; i++) {
    if (first_column[i] < 0) continue;
    // A copy: the new pieces go on the same vector.
    const Piece p = pieces_[i];
    const Reach *r = reach.data() + first_column[i];
    int x = 0;
    const int width = p.x1 - p.x0;
    while (x < width) {
      if (r[x].bottom < 0 || r[x].bottom - r[x].top >= thickest) {
        x++;
        continue;
      }
      int top = r[x].top, bottom = r[x].bottom, end = x + 1, last = x;
      for (int k = x + 1; k < width && k - last <= kRowGap; k++) {
        if (r[k].bottom < 0) continue;
        const int t = std::min(top, r[k].top),
                  b = std::max(bottom, r[k].bottom);
        if (b - t >= thickest) break;
        top = t;
        bottom = b;
        last = k;
        end = k + 1;
      }
      if (end - x >= kShortestPiece) {
        const int id = static_cast<int>(pieces_.size());
        pieces_.push_back({p.x0 + x, top, p.x0 + end, bottom + 1, 0, id});
        for (int k = x; k < end; k++) split_of[first_column[i] + k] = id;
        any = true;
      }
      x = end;
    }
  }
  if (!any) return;
  // Each block to its stretch's piece, or back to what is left of its
  // tall piece, whose box shrinks to that.
  std::vector<int> column0(n);
  for (int i = 0; i < n; i++) {
    column0[i] = pieces_[i].x0;
    if (first_column[i] >= 0) {
      pieces_[i].x0 = pieces_[i].y0 = 1 << 30;
      pieces_[i].x1 = pieces_[i].y1 = -1;
      pieces_[i].blocks = 0;
    }
  }
  for (const int block : thin_list_) {
    int &i = piece_of_[block];
    if (i >= n || first_column[i] < 0) continue;
    const int x = block % bx, y = block / bx;
    const int split = split_of[first_column[i] + x - column0[i]];
    if (split >= 0) i = split;
    pieces_[i].add_block(x, y);
  }
  // A tall piece all cut up keeps no columns.
  for (int i = 0; i < n; i++)
    if (first_column[i] >= 0 && pieces_[i].blocks == 0)
      pieces_[i].x0 = pieces_[i].x1 = pieces_[i].y0 = pieces_[i].y1 = 0;
}

void ThinBands::chain_pieces() {
  const int n = static_cast<int>(pieces_.size());
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      const Piece &a = pieces_[i], &b = pieces_[j];
      if (i == j || b.x0 < a.x1 || !flat(a) || !flat(b)) continue;
      if (a.y0 - kChainRows >= b.y1 || b.y0 - kChainRows >= a.y1) continue;
      // Across a short gap (where the band hardly moves), or across movers
      // it passes: where the two share rows and each piece's rows move on
      // past its end (a mover's outline takes them over).  A piece that
      // only comes within kChainRows of the other's rows there is an
      // outline's arc beside the band, not more of it: the top of a head
      // that a tape touches, whose blocks set apart would cut the head off
      // its mover.
      const int gap = b.x0 - a.x1;
      const int rows0 = std::min(a.y0, b.y0) - 1;
      const int rows1 = std::max(a.y1, b.y1) + 1;
      const bool share_rows = std::min(a.y1, b.y1) > std::max(a.y0, b.y0);
      if (gap > kChainGap &&
          !(share_rows && moves_in(a.x1, a.x1 + kEndReach, rows0, rows1) &&
            moves_in(b.x0 - kEndReach, b.x0, rows0, rows1)))
        continue;
      const int ra = chain_root(i), rb = chain_root(j);
      if (ra != rb) pieces_[std::max(ra, rb)].chain = std::min(ra, rb);
    }
}

void ThinBands::find_movers(const std::vector<uint8_t> &candidate, int reach) {
  const int bx = blocks_x_, by = blocks_y_, nw = words_;
  const size_t grid_words = static_cast<size_t>(by) * nw;
  // What a band would not join: moving blocks outside every candidate.
  others_.assign(moving_, moving_ + grid_words);
  for (const int block : thin_list_)
    if (candidate[chain_root(piece_of_[block])])
      others_[static_cast<size_t>(block / bx) * nw + (block % bx) / 64] &=
          ~(uint64_t{1} << (block % bx % 64));
  // Blocks reach apart join: grown by half of it each way they touch.
  const int half = reach / 2;
  grown_.assign(grid_words, 0);
  row_bits_.resize(nw);
  const uint64_t last_word =
      bx % 64 ? (uint64_t{1} << (bx % 64)) - 1 : ~uint64_t{0};
  for (int y = 0; y < by; y++) {
    uint64_t *bits = row_bits_.data();
    std::copy(others_.begin() + static_cast<ptrdiff_t>(y) * nw,
              others_.begin() + static_cast<ptrdiff_t>(y + 1) * nw, bits);
    for (int k = 0; k < half; k++) {
      uint64_t below = 0;
      for (int i = 0; i < nw; i++) {
        const uint64_t w = bits[i], above = i + 1 < nw ? bits[i + 1] : 0;
        bits[i] = w | w << 1 | below >> 63 | w >> 1 | above << 63;
        below = w;
      }
    }
    bits[nw - 1] &= last_word;
    for (int ny = std::max(0, y - half); ny <= std::min(by - 1, y + half); ny++)
      for (int i = 0; i < nw; i++)
        grown_[static_cast<size_t>(ny) * nw + i] |= bits[i];
  }
  // The grown blocks' runs along rows, joined with the runs they overlap
  // in the row above: each set of joined runs is a mover.
  mover_runs_.clear();
  row_start_.assign(by + 1, 0);
  auto root = [this](int r) {
    while (mover_runs_[r].parent != r) {
      mover_runs_[r].parent = mover_runs_[mover_runs_[r].parent].parent;
      r = mover_runs_[r].parent;
    }
    return r;
  };
  for (int y = 0; y < by; y++) {
    row_start_[y] = static_cast<int>(mover_runs_.size());
    const uint64_t *g = grown_.data() + static_cast<size_t>(y) * nw;
    int start = -1;
    for (int x = 0; x <= bx; x++) {
      const bool set = x < bx && ((g[x / 64] >> (x % 64)) & 1);
      if (set && start < 0) start = x;
      if (set || start < 0) continue;
      const int index = static_cast<int>(mover_runs_.size());
      mover_runs_.push_back({start, x, index});
      if (y > 0)
        for (int k = row_start_[y - 1]; k < row_start_[y]; k++)
          if (mover_runs_[k].x0 < x && start < mover_runs_[k].x1) {
            const int a = root(index), b = root(k);
            if (a != b) mover_runs_[std::max(a, b)].parent = std::min(a, b);
          }
      start = -1;
    }
  }
  row_start_[by] = static_cast<int>(mover_runs_.size());
  movers_.assign(mover_runs_.size(), Movers{0, 1 << 30, -1});
  for (size_t k = 0; k < mover_runs_.size(); k++) {
    Movers &m = movers_[root(static_cast<int>(k))];
    // Back to the blocks themselves: the growing added half each side.
    m.x0 = std::min(m.x0, std::min(bx, mover_runs_[k].x0 + half));
    m.x1 = std::max(m.x1, std::max(0, mover_runs_[k].x1 - half));
  }
  for (size_t k = 0; k < mover_runs_.size(); k++) {
    mover_runs_[k].parent = root(static_cast<int>(k));
    Movers &m = movers_[k];
    if (m.x1 >= 0) m.widest = std::max(1, m.x1 - m.x0);
  }
}

ThinBands::Movers ThinBands::movers_beside(int chain, int reach) {
  const int bx = blocks_x_, by = blocks_y_;
  // A chain block within reach of a mover's block lies within reach - half
  // of its grown blocks.
  const int near_reach = reach - reach / 2;
  Movers near{0, 1 << 30, -1};
  touched_.assign(movers_.size(), 0);
  for (const int block : thin_list_) {
    if (chain_root(piece_of_[block]) != chain) continue;
    const int x = block % bx, y = block / bx;
    for (int ny = std::max(0, y - near_reach);
         ny <= std::min(by - 1, y + near_reach); ny++) {
      // The row's runs that come within near_reach of x.
      for (int k = row_start_[ny]; k < row_start_[ny + 1]; k++) {
        const MoverRun &r = mover_runs_[k];
        if (r.x1 <= x - near_reach || r.x0 > x + near_reach) continue;
        const int id = r.parent;
        if (touched_[id]) continue;
        touched_[id] = 1;
        const Movers &m = movers_[id];
        near.widest = std::max(near.widest, m.widest);
        near.x0 = std::min(near.x0, m.x0);
        near.x1 = std::max(near.x1, m.x1);
      }
    }
  }
  return near;
}

std::vector<int> ThinBands::held_blocks() {
  std::vector<int> held(pieces_.size(), 0);
  if (remembered_.size() != band_bits_.size()) return held;
  for (const int block : thin_list_) {
    const int x = block % blocks_x_, y = block / blocks_x_;
    if ((remembered_[static_cast<size_t>(y) * words_ + x / 64] >> (x % 64)) & 1)
      held[chain_root(piece_of_[block])]++;
  }
  return held;
}

void ThinBands::remember_bands(const std::vector<uint8_t> &proven) {
  // Grown along columns: a ripple moves it up and down.
  const int nw = words_;
  remembered_.assign(band_bits_.size(), 0);
  for (const int block : thin_list_) {
    if (!proven[chain_root(piece_of_[block])]) continue;
    const int x = block % blocks_x_, y = block / blocks_x_;
    for (int k = std::max(0, y - kChainRows);
         k <= std::min(blocks_y_ - 1, y + kChainRows); k++)
      remembered_[static_cast<size_t>(k) * nw + x / 64] |= uint64_t{1}
                                                           << (x % 64);
  }
  frames_unseen_ = 0;
}

bool ThinBands::find(const uint64_t *moving, int blocks_x, int blocks_y,
                     int words, int reach) {
  if (++frames_unseen_ > kBandMemory || blocks_x != blocks_x_ ||
      blocks_y != blocks_y_)
    remembered_.clear();
  moving_ = moving;
  blocks_x_ = blocks_x;
  blocks_y_ = blocks_y;
  words_ = words;
  band_bits_.assign(static_cast<size_t>(blocks_y) * words, 0);
  if (!mark_thin_columns()) return false;
  collect_pieces();
  split_tall_pieces();
  chain_pieces();

  struct Chain {
    int x0 = 1 << 30, x1 = -1, covered = 0, tallest = 0, blocks = 0;
  };
  std::vector<Chain> chains(pieces_.size());
  for (size_t i = 0; i < pieces_.size(); i++) {
    const Piece &p = pieces_[i];
    Chain &c = chains[chain_root(static_cast<int>(i))];
    c.x0 = std::min(c.x0, p.x0);
    c.x1 = std::max(c.x1, p.x1);
    c.covered += p.x1 - p.x0;
    c.tallest = std::max(c.tallest, p.y1 - p.y0);
    c.blocks += p.blocks;
  }
  const int thickest = thickest_band(blocks_x);
  std::vector<uint8_t> is_band(pieces_.size(), 0);
  bool any = false;
  for (size_t i = 0; i < pieces_.size(); i++) {
    const Chain &c = chains[i];
    if (c.x1 < 0) continue;
    const int span = c.x1 - c.x0;
    is_band[i] = span >= least_span() && c.covered >= kBandCover * span &&
                 c.tallest <= kBandRipple * thickest &&
                 span >= kBandElongation * c.tallest;
    any = any || is_band[i];
  }
  if (!any) return false;
  // A band passes movers much narrower than itself, and runs on beyond
  // them.  One that passes none (or only specks) joins nothing: it is a
  // mover itself (a flat bar rising, a wide lid opening, a figure seen
  // only by its shoulders); one that ends where what it touches ends is
  // that mover's edge (the shoulders of someone close, the top of an arm
  // reaching in).
  const std::vector<uint8_t> candidate = is_band;
  const std::vector<int> held = held_blocks();
  std::vector<uint8_t> proven(pieces_.size(), 0);
  find_movers(candidate, reach);
  any = false;
  for (size_t i = 0; i < pieces_.size(); i++)
    if (candidate[i]) {
      const Movers m = movers_beside(static_cast<int>(i), reach);
      const Chain &c = chains[i];
      const double beyond = kBandPast * blocks_x;
      const bool crosses = c.x0 <= kBandBeyond * blocks_x &&
                           c.x1 >= (1.0 - kBandBeyond) * blocks_x;
      const bool past_movers = c.x0 <= m.x0 - beyond || c.x1 >= m.x1 + beyond;
      // Movers side by side that touch are one as wide as them all: a
      // chain that crosses the picture and runs on past them is not their
      // edge however much of the picture they fill.
      const bool passes = m.widest >= kBandMoverLeast * blocks_x &&
                          (c.x1 - c.x0 >= kBandOverMovers * m.widest ||
                           (crosses && past_movers));
      proven[i] = passes && (crosses || past_movers);
      // Where a proven band was a moment ago, one is again: it need not
      // show again how far it runs past the movers, which may hide much
      // of it.  Only proven bands are remembered, so that nothing holds
      // itself on.
      is_band[i] = proven[i] || (passes && held[i] >= kBandHeld * c.blocks);
      any = any || is_band[i];
    }
  if (!any) return false;
  bool any_proven = false;
  for (const int block : thin_list_) {
    const int chain = chain_root(piece_of_[block]);
    if (!is_band[chain]) continue;
    const int x = block % blocks_x, y = block / blocks_x;
    band_bits_[static_cast<size_t>(y) * words + x / 64] |= uint64_t{1}
                                                           << (x % 64);
    any_proven = any_proven || proven[chain];
  }
  if (any_proven) remember_bands(proven);
  return true;
}

}  // namespace reldisp
