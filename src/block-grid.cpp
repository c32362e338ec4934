// SPDX-License-Identifier: LGPL-2.1-or-later

#include "block-grid.hpp"

#include <algorithm>

#include "bit-rows.hpp"
#include "reldisp-core.h"

namespace reldisp {

void BlockGrid::mark_moving(const FramePair &pair, uint16_t gain_q8,
                            double block_threshold, uint8_t *copy) {
  const int w = pair.width, h = pair.height;
  blocks_x_ = (w + kBlockSize - 1) / kBlockSize;
  blocks_y_ = (h + kBlockSize - 1) / kBlockSize;
  block_words_ = (blocks_x_ + 63) / 64;
  moving_bits_.resize(static_cast<size_t>(blocks_y_) * block_words_);
  row_moves_.resize(blocks_y_);
  const int last_columns = w % kBlockSize;
  for (int by = 0; by < blocks_y_; by++) {
    const int y = by * kBlockSize;
    const int rows = std::min(kBlockSize, h - y);
    row_moves_[by] = kernels_.moving_blocks(
        pair.cur_row(y), pair.cur_stride, pair.ref_row(y), pair.ref_stride,
        copy ? copy + static_cast<size_t>(y) * w : nullptr, w, rows, gain_q8,
        static_cast<uint32_t>(block_threshold * rows * kBlockSize),
        static_cast<uint32_t>(block_threshold * rows * last_columns),
        moving_bits_.data() + static_cast<size_t>(by) * block_words_, w);
  }
}

void BlockComponent::take_in(const BlockComponent &o) {
  // A side stays divided where what is taken in does not reach past it.
  if (o.active_x0 < active_x0) divided_left = o.divided_left;
  if (o.active_x1 > active_x1) divided_right = o.divided_right;
  x0 = std::min(x0, o.x0);
  y0 = std::min(y0, o.y0);
  x1 = std::max(x1, o.x1);
  y1 = std::max(y1, o.y1);
  active_x0 = std::min(active_x0, o.active_x0);
  active_y0 = std::min(active_y0, o.active_y0);
  active_x1 = std::max(active_x1, o.active_x1);
  active_y1 = std::max(active_y1, o.active_y1);
  moving_blocks += o.moving_blocks;
}

namespace {

// bits |= (bits << step) | (bits >> step) along a row of nw words, bit x of
// the row being bit x % 64 of word x / 64; scratch holds nw words.
void shift_or(uint64_t *bits, int nw, int step, uint64_t *scratch) {
  if (step < 64) {
    // In place: the word below is kept as it was before this pass.
    uint64_t below = 0;
    for (int i = 0; i < nw; i++) {
      const uint64_t word = bits[i];
      const uint64_t above = i + 1 < nw ? bits[i + 1] : 0;
      bits[i] = word | word << step | below >> (64 - step) | word >> step |
                above << (64 - step);
      below = word;
    }
    return;
  }
  for (int i = 0; i < nw; i++) scratch[i] = bits[i];
  const int words = step / 64, offset = step % 64;
  for (int i = 0; i < nw; i++) {
    uint64_t from_below = 0, from_above = 0;  // bits x - step, x + step
    const int lo = i - words, hi = i + words;
    if (lo >= 0) {
      from_below = scratch[lo] << offset;
      if (offset && lo > 0) from_below |= scratch[lo - 1] >> (64 - offset);
    }
    if (hi < nw) {
      from_above = scratch[hi] >> offset;
      if (offset && hi + 1 < nw) from_above |= scratch[hi + 1] << (64 - offset);
    }
    bits[i] |= from_below | from_above;
  }
}

// The first bit at or after from that is set (clear), or nw * 64.
int next_bit(const uint64_t *bits, int nw, int from, bool set) {
  int i = from / 64;
  if (i >= nw) return nw * 64;
  uint64_t word = (set ? bits[i] : ~bits[i]) & (~uint64_t{0} << (from % 64));
  while (!word) {
    if (++i == nw) return nw * 64;
    word = set ? bits[i] : ~bits[i];
  }
  return i * 64 + __builtin_ctzll(word);
}

// The last set bit before end, or -1.
int last_bit_before(const uint64_t *bits, int end) {
  if (end <= 0) return -1;
  int i = (end - 1) / 64;
  const int used = (end - 1) % 64 + 1;  // bits of word i below end
  uint64_t word =
      bits[i] & (used == 64 ? ~uint64_t{0} : (uint64_t{1} << used) - 1);
  while (!word) {
    if (--i < 0) return -1;
    word = bits[i];
  }
  return i * 64 + 63 - __builtin_clzll(word);
}

// The set bits in [from, to).
int count_bits(const uint64_t *bits, int from, int to) {
  int count = 0;
  while (from < to) {
    const int i = from / 64, lo = from % 64;
    const int hi = std::min(64, lo + (to - from));
    uint64_t word = bits[i] >> lo;
    if (hi - lo < 64) word &= (uint64_t{1} << (hi - lo)) - 1;
    count += popcount(word);
    from += hi - lo;
  }
  return count;
}

bool test_bit(const uint64_t *bits, int i) {
  return (bits[i / 64] >> (i % 64)) & 1;
}

// A piece with fewer moving blocks than this, at 160 blocks (640 px)
// across, is too little to be a mover of its own: a head above shoulders,
// a walker's lower legs below arms swinging.  Scaled with the width.
constexpr int kLeastMoverBlocks = 32;
constexpr int kLeastMoverWidth = 160;

// A mover this many times wider than tall (its moving blocks, not the
// margin grown around them) is long and thin: a tape, a bar, a cable.
constexpr int kLongThin = 5;
// A piece too little to be a mover of its own this many times wider than
// tall is flat: feet, or a piece of such a band.
constexpr int kFlatPiece = 2;

bool long_thin(const BlockComponent &c) {
  return c.active_x1 - c.active_x0 >= kLongThin * (c.active_y1 - c.active_y0);
}

// Whether b reaches past a side where a was divided from another mover:
// joined, they would join what the division parted.
bool reaches_past_division(const BlockComponent &a, const BlockComponent &b) {
  return (a.divided_left && b.active_x0 < a.active_x0) ||
         (a.divided_right && b.active_x1 > a.active_x1);
}

// Whether a and b, sharing columns, are one mover: their boxes overlap or
// touch (pieces stacked up), or one of them is too little to be a mover of
// its own.  Columns alone do not join two movers: one further up or down
// the picture (a second row of people, a tape above their heads) stays
// apart.  A long thin mover joins nothing it passes, and a flat little
// piece above a mover is no head of it (a piece of the band running over
// it): each would join every mover under it into one.
bool one_mover(const BlockComponent &a, const BlockComponent &b,
               int least_blocks) {
  if (b.x1 <= a.x0 || b.x0 >= a.x1 || a.band || b.band) return false;
  if (reaches_past_division(a, b) || reaches_past_division(b, a)) return false;
  if ((long_thin(a) && a.moving_blocks >= least_blocks) ||
      (long_thin(b) && b.moving_blocks >= least_blocks))
    return false;
  if (b.y1 >= a.y0 && b.y0 <= a.y1) return true;
  const bool a_smaller = a.moving_blocks < b.moving_blocks;
  const BlockComponent &piece = a_smaller ? a : b, &mover = a_smaller ? b : a;
  if (piece.moving_blocks >= least_blocks) return false;
  const bool flat = piece.active_x1 - piece.active_x0 >=
                    kFlatPiece * (piece.active_y1 - piece.active_y0);
  return !(flat && piece.y1 <= mover.y0);
}

}  // namespace

void BlockGrid::find_components(int merge_blocks, bool single_region) {
  const int bx = blocks_x_, by = blocks_y_;
  // Growing the moving blocks by merge_blocks joins the parts of one mover
  // (an arm and a torso) and leaves a margin around each.  The grid is
  // grown as bits, 64 blocks to a word: along rows, then along columns.
  const int m = merge_blocks;
  const int nw = (bx + 63) / 64;
  const size_t grid_words = static_cast<size_t>(by) * nw;
  // Grown by m each, blocks 2m + 1 apart touch.
  has_bands_ =
      !single_region && bands_.find(moving_bits_.data(), bx, by, nw, 2 * m + 1);
  if (has_bands_) {
    mover_bits_.resize(grid_words);
    for (size_t k = 0; k < grid_words; k++)
      mover_bits_[k] = moving_bits_[k] & ~bands_.bands()[k];
  }
  const uint64_t last_word_mask =
      bx % 64 ? (uint64_t{1} << (bx % 64)) - 1 : ~uint64_t{0};
  shift_scratch_.resize(nw);
  row_bits_.resize(grid_words);
  for (int y = 0; y < by; y++) {
    uint64_t *bits = row_bits_.data() + static_cast<size_t>(y) * nw;
    if (!row_moves_[y]) {
      std::fill(bits, bits + nw, 0);
      continue;
    }
    for (int i = 0; i < nw; i++) bits[i] = mover_row(y)[i];
    // Dilation by m as dilations by growing steps: radius r and step
    // s <= r + 1 give radius r + s with no gap.
    for (int r = 0; r < m;) {
      const int step = std::min(r + 1, m - r);
      shift_or(bits, nw, step, shift_scratch_.data());
      r += step;
    }
    bits[nw - 1] &= last_word_mask;
  }
  // The same steps along columns, whole rows of words at a time.
  grown_bits_.resize(grid_words);
  for (int r = 0; r < m;) {
    const int step = std::min(r + 1, m - r);
    // Row y + step lies step * nw words on: the grid as one array.
    const size_t shift = std::min(grid_words, static_cast<size_t>(step) * nw);
    uint64_t *out = row_bits_.data();
    const uint64_t *in = grown_bits_.data();
    std::copy(out, out + grid_words, grown_bits_.data());
    for (size_t k = shift; k < grid_words; k++) out[k] |= in[k - shift];
    for (size_t k = 0; k + shift < grid_words; k++) out[k] |= in[k + shift];
    r += step;
  }

  // Runs of grown blocks, joined with the overlapping runs of the row above.
  runs_.clear();
  auto root = [this](int i) {
    while (runs_[i].parent != i) {
      runs_[i].parent = runs_[runs_[i].parent].parent;
      i = runs_[i].parent;
    }
    return i;
  };
  size_t above_begin = 0, above_end = 0;
  for (int y = 0; y < by; y++) {
    const size_t row_begin = runs_.size();
    const uint64_t *g = row_bits_.data() + static_cast<size_t>(y) * nw;
    int x = next_bit(g, nw, 0, true);
    while (x < bx) {
      const int start = x;
      x = std::min(bx, next_bit(g, nw, start, false));
      const int index = static_cast<int>(runs_.size());
      runs_.push_back({y, start, x, index});
      // Both rows' runs are in order: the ones above that end before this
      // one starts are done with for the rest of the row too.
      while (above_begin < above_end && runs_[above_begin].x1 <= start)
        above_begin++;
      for (size_t j = above_begin; j < above_end && runs_[j].x0 < x; j++) {
        const int a = root(index), b = root(static_cast<int>(j));
        if (a != b) runs_[std::max(a, b)].parent = std::min(a, b);
      }
      x = x < bx ? next_bit(g, nw, x, true) : bx;
    }
    above_begin = row_begin;
    above_end = runs_.size();
  }

  components_.clear();
  std::vector<int> &component_of = scratch_index_;
  component_of.assign(runs_.size(), -1);
  for (size_t i = 0; i < runs_.size(); i++) {
    const int r = root(static_cast<int>(i));
    const BlockComponent piece = run_piece(runs_[i]);
    int &c = component_of[r];
    if (c < 0) {
      c = static_cast<int>(components_.size());
      components_.push_back(piece);
    } else {
      components_[c].take_in(piece);
    }
    runs_[i].parent = r;  // flattened: a run's root names its component
  }
  run_component_.resize(runs_.size());
  for (size_t i = 0; i < runs_.size(); i++)
    run_component_[i] = component_of[runs_[i].parent];
  if (single_region && components_.size() > 1) {
    BlockComponent all = components_[0];
    for (const BlockComponent &c : components_) all.take_in(c);
    components_.assign(1, all);
    run_component_.assign(runs_.size(), 0);
    return;
  }

  divide_components();
  join_movers();
  if (has_bands_) add_band_component();
}

int BlockGrid::least_mover_blocks() const {
  return std::max(1, kLeastMoverBlocks * blocks_x_ / kLeastMoverWidth);
}

BlockComponent BlockGrid::run_piece(const Run &run) const {
  // The run's moving blocks; a run grown from the rows around it has none.
  const uint64_t *moving = mover_row(run.y);
  const int first =
      std::min(run.x1, next_bit(moving, block_words_, run.x0, true));
  const int last = first < run.x1 ? last_bit_before(moving, run.x1) : -1;
  BlockComponent piece{run.x0,    run.y, run.x1, run.y + 1, blocks_x_,
                       blocks_y_, 0,     0,      0};
  if (first <= last) {
    piece.active_x0 = first;
    piece.active_y0 = run.y;
    piece.active_x1 = last + 1;
    piece.active_y1 = run.y + 1;
    piece.moving_blocks = count_bits(moving, first, last + 1);
  }
  return piece;
}

void BlockGrid::join_movers() {
  // Joined where they are one mover (one_mover), then again where what
  // was joined makes one.
  const int least_blocks = least_mover_blocks();
  std::vector<int> &merged_into = scratch_merge_;
  merged_into.resize(components_.size());
  for (size_t i = 0; i < components_.size(); i++)
    merged_into[i] = static_cast<int>(i);
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t i = 0; i < components_.size(); i++) {
      if (merged_into[i] != static_cast<int>(i)) continue;
      for (size_t j = i + 1; j < components_.size(); j++) {
        if (merged_into[j] != static_cast<int>(j)) continue;
        BlockComponent &a = components_[i];
        const BlockComponent &b = components_[j];
        if (!one_mover(a, b, least_blocks)) continue;
        a.take_in(b);
        merged_into[j] = static_cast<int>(i);
        changed = true;
      }
    }
  }
  // Renumber the survivors densely.
  std::vector<int> &renumbered = scratch_renumber_;
  renumbered.assign(components_.size(), -1);
  size_t kept = 0;
  for (size_t i = 0; i < components_.size(); i++) {
    if (merged_into[i] != static_cast<int>(i)) continue;
    renumbered[i] = static_cast<int>(kept);
    components_[kept++] = components_[i];
  }
  auto final_of = [&](int c) {
    while (merged_into[c] != c) c = merged_into[c];
    return renumbered[c];
  };
  for (int &c : run_component_) c = final_of(c);
  components_.resize(kept);
}

BandBlocks BlockGrid::band_blocks() const {
  BandBlocks b;
  if (!has_bands_) return b;
  b.bits = bands_.bands().data();
  b.words = block_words_;
  b.blocks_x = blocks_x_;
  b.blocks_y = blocks_y_;
  b.block_size = kBlockSize;
  return b;
}

void BlockGrid::add_band_component() {
  const int nw = block_words_;
  const int label = static_cast<int>(components_.size());
  BlockComponent band{blocks_x_, blocks_y_, 0, 0, blocks_x_,
                      blocks_y_, 0,         0, 0};
  band.band = true;
  for (int y = 0; y < blocks_y_; y++) {
    const uint64_t *bits = bands_.bands().data() + static_cast<size_t>(y) * nw;
    int x = next_bit(bits, nw, 0, true);
    while (x < blocks_x_) {
      const int end = std::min(blocks_x_, next_bit(bits, nw, x, false));
      const int index = static_cast<int>(runs_.size());
      runs_.push_back({y, x, end, index});
      run_component_.push_back(label);
      band.take_in({x, y, end, y + 1, x, y, end, y + 1, end - x});
      x = end < blocks_x_ ? next_bit(bits, nw, end, true) : blocks_x_;
    }
  }
  components_.push_back(band);
}

void BlockGrid::label_blocks(std::vector<uint16_t> &labels) const {
  labels.assign(static_cast<size_t>(blocks_x_) * blocks_y_, kNoLabel);
  for (size_t i = 0; i < runs_.size(); i++) {
    const Run &run = runs_[i];
    uint16_t *row = labels.data() + static_cast<size_t>(run.y) * blocks_x_;
    const auto label =
        static_cast<uint16_t>(std::min<int>(run_component_[i], kNoLabel - 1));
    for (int x = run.x0; x < run.x1; x++) row[x] = label;
  }
}

namespace {

// Words in a row of the block grid at the largest frame side.
constexpr int kMaxGridWords = (RELDISP_MAX_FRAME_SIDE / kBlockSize + 63) / 64;

// A pixel rectangle's whole and cut blocks along x.
struct BlockSpan {
  int x0, x1, y0, y1;
  int whole_begin, whole_end;
  int cut[2], n_cut;
  BlockSpan(int x0_, int x1_, int y0_, int y1_)
      : x0(x0_), x1(x1_), y0(y0_), y1(y1_), n_cut(0) {
    whole_begin = (x0 + kBlockSize - 1) / kBlockSize;
    whole_end = x1 / kBlockSize;
    if (x0 % kBlockSize) cut[n_cut++] = x0 / kBlockSize;
    if (x1 % kBlockSize && (n_cut == 0 || cut[0] != (x1 - 1) / kBlockSize))
      cut[n_cut++] = (x1 - 1) / kBlockSize;
  }
  // The area of the cut blocks in [bx0, bx1) that move, in rows rows.
  uint64_t cut_area(const uint64_t *moving, int bx0, int bx1, int rows) const;
};

int overlap(int a0, int a1, int b0, int b1) {
  return std::max(0, std::min(a1, b1) - std::max(a0, b0));
}

uint64_t BlockSpan::cut_area(const uint64_t *moving, int bx0, int bx1,
                             int rows) const {
  uint64_t area = 0;
  for (int c = 0; c < n_cut; c++) {
    const int b = cut[c];
    if (b >= bx0 && b < bx1 && test_bit(moving, b))
      area += static_cast<uint64_t>(
                  overlap(b * kBlockSize, (b + 1) * kBlockSize, x0, x1)) *
              rows;
  }
  return area;
}

}  // namespace

uint64_t BlockGrid::moving_block_area(const int (&rect)[4]) const {
  const BlockSpan s(rect[0], rect[1], rect[2], rect[3]);
  if (s.x0 >= s.x1 || s.y0 >= s.y1) return 0;
  // The whole blocks' columns as a mask, the same for every row.
  const int first_word = s.whole_begin / 64;
  const int end_word = std::max(first_word, (s.whole_end + 63) / 64);
  uint64_t masks[kMaxGridWords];
  for (int i = first_word; i < end_word; i++)
    masks[i - first_word] = columns_in_word(i, s.whole_begin, s.whole_end);
  uint64_t area = 0;
  for (int by = s.y0 / kBlockSize; by <= (s.y1 - 1) / kBlockSize; by++) {
    const int rows =
        overlap(by * kBlockSize, (by + 1) * kBlockSize, s.y0, s.y1);
    const uint64_t *moving = moving_row(by);
    int whole = 0;
    for (int i = first_word; i < end_word; i++)
      whole += popcount(moving[i] & masks[i - first_word]);
    area += static_cast<uint64_t>(whole) * kBlockSize * rows +
            s.cut_area(moving, 0, blocks_x_, rows);
  }
  return area;
}

void BlockGrid::moving_block_areas(int label, const int (*rects)[4],
                                   int n_rects, uint64_t *areas) const {
  // Whole blocks are counted a row at a time; at most two are cut.
  BlockSpan spans[2] = {BlockSpan(0, 0, 0, 0), BlockSpan(0, 0, 0, 0)};
  for (int k = 0; k < n_rects; k++) {
    spans[k] = BlockSpan(rects[k][0], rects[k][1], rects[k][2], rects[k][3]);
    areas[k] = 0;
  }
  for (size_t i = 0; i < runs_.size(); i++) {
    const Run &run = runs_[i];
    if (run_component_[i] != label) continue;
    const uint64_t *moving = mover_row(run.y);
    for (int k = 0; k < n_rects; k++) {
      const BlockSpan &s = spans[k];
      if (s.x0 >= s.x1) continue;
      const int rows =
          overlap(run.y * kBlockSize, (run.y + 1) * kBlockSize, s.y0, s.y1);
      if (!rows) continue;
      const int whole = count_bits(moving, std::max(run.x0, s.whole_begin),
                                   std::min(run.x1, s.whole_end));
      areas[k] += static_cast<uint64_t>(whole) * kBlockSize * rows +
                  s.cut_area(moving, run.x0, run.x1, rows);
    }
  }
}

}  // namespace reldisp
