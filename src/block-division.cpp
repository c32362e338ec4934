// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Dividing a component of grown moving blocks along its columns where it
// holds more than one mover: people walking side by side, whose margins
// touch across a narrow gap, and a tape or a shadow that runs from a mover
// far beyond anything a limb of it could reach.

#include <algorithm>
#include <vector>

#include "bit-rows.hpp"
#include "block-grid.hpp"

namespace reldisp {

namespace {

// A column of a component with at most this many moving blocks at 160
// blocks (640 px) across is thin there: a tape, a thin limb, or the gap
// between two movers with a tape behind it.  Scaled with the width.
constexpr int kThinColumnBlocks = 2;
constexpr int kReferenceBlocks = 160;
// A body, between thin stretches, has half a mover's least blocks, is this
// many thin columns' worth of blocks high (taller than a band or a ripple
// of it) and this much filled (sparse specks, leaves in the wind, are no
// body).
constexpr int kBodyThinHeights = 4;
constexpr double kBodyFill = 0.15;
// A thin stretch whose own motion spans more than this much of its bodies'
// height is their outline between them (a near figure's flat torso over
// its legs), and divides nothing.
constexpr double kOutlineHeight = 0.4;
// No limb reaches sideways from a body much more than half the body's
// height: a thin stretch this many times its height long, kLeastPassing
// columns at least, with motion in kPassingCover of its columns (a tape
// is whole, specks are not), is something else passing (a tape, a
// shadow), a part of its own.
constexpr double kPassingReach = 0.75;
constexpr int kLeastPassing = 6;
constexpr double kPassingCover = 0.75;
// Two bodies are two movers when the shorter is this much of the taller's
// height (an arm or a hand beside a body is far shorter than it, two
// people side by side are alike), across kLeastGapColumns columns at least
// with nothing moving in them (a narrower gap is a fold of one outline).
constexpr double kAlikeHeight = 0.6;
constexpr int kLeastGapColumns = 2;
// Or, with nothing at all moving between them, when the shorter is this
// much of the taller's height and at least kBodyWidth times as wide as it
// is high: a body of its own (a walker beside two walking one behind the
// other, whose outlines make one body twice its height), where a limb
// swung clear of its body is as tall but far narrower (at 0.45 of the
// height without the width asked, the `two` scenario's far figure was
// divided from itself).
constexpr double kBesideHeight = 0.45;
constexpr double kBodyWidth = 0.25;

// A stretch of a component's columns, all thin or none; the moving blocks
// in it and the rows they span.
struct Stretch {
  int x0, x1;
  bool thin;
  int blocks;
  int y0, y1;
  int moving_columns;  // columns with a moving block
  int height() const { return std::max(0, y1 - y0); }
  void take_in(const Stretch &s) {
    x1 = s.x1;
    blocks += s.blocks;
    moving_columns += s.moving_columns;
    y0 = std::min(y0, s.y0);
    y1 = std::max(y1, s.y1);
  }
};

// Joins neighbouring stretches that are alike thin or not.
void join_alike(std::vector<Stretch> &stretches) {
  std::vector<Stretch> joined;
  for (const Stretch &s : stretches)
    if (!joined.empty() && joined.back().thin == s.thin)
      joined.back().take_in(s);
    else
      joined.push_back(s);
  stretches.swap(joined);
}

// What a division is made on: the least a mover has, and how thin a
// column is.
struct DivisionScale {
  int least_blocks;
  int thin_blocks;
  // Whether a stretch that is not thin is a mover's body.
  bool body(const Stretch &s) const {
    return 2 * s.blocks >= least_blocks &&
           s.height() >= kBodyThinHeights * thin_blocks &&
           s.blocks >= kBodyFill * (s.x1 - s.x0) * s.height();
  }
};

// The columns of a component as stretches: the moving blocks per column
// (count[x - x0]) and the top and bottom ones' rows.  Bodies and thin
// stretches between them alternate.
std::vector<Stretch> stretches_of(int x0, const std::vector<int> &count,
                                  const std::vector<int> &top,
                                  const std::vector<int> &bottom,
                                  const DivisionScale &scale) {
  std::vector<Stretch> out;
  for (size_t i = 0; i < count.size(); i++) {
    // An empty column's rows (top past bottom) take in as none.
    const Stretch column{x0 + static_cast<int>(i),
                         x0 + static_cast<int>(i) + 1,
                         count[i] <= scale.thin_blocks,
                         count[i],
                         top[i],
                         bottom[i],
                         count[i] > 0 ? 1 : 0};
    if (!out.empty() && out.back().thin == column.thin)
      out.back().take_in(column);
    else
      out.push_back(column);
  }
  // A thin stretch narrower than a gap is part of the bodies around it;
  // what is too little to be a body (a hand at the end of an arm, a
  // ripple of a tape) is part of the thin stretches around it.
  for (size_t i = 1; i + 1 < out.size(); i++)
    if (out[i].thin && out[i].x1 - out[i].x0 < kLeastGapColumns)
      out[i].thin = false;
  join_alike(out);
  for (Stretch &s : out)
    if (!s.thin && !scale.body(s)) s.thin = true;
  join_alike(out);
  return out;
}

// Where a component is divided, from its stretches.
// grid.clear_columns(x0, x1, y0, y1): how many columns of [x0, x1) hold
// no moving block of any mover on rows [y0, y1); grid.moving_rows(x0, x1):
// how many rows the movers' blocks in those columns span.
template <typename Grid>
ComponentDivision division_of(const std::vector<Stretch> &stretches,
                              const Grid &grid) {
  ComponentDivision division;
  std::vector<int> &cuts = division.cuts;
  for (size_t i = 0; i < stretches.size(); i++) {
    const Stretch &t = stretches[i];
    if (!t.thin) continue;
    const Stretch *before = i > 0 ? &stretches[i - 1] : nullptr;
    const Stretch *after =
        i + 1 < stretches.size() ? &stretches[i + 1] : nullptr;
    if (!before && !after) continue;
    const int reach =
        std::max(before ? before->height() : 0, after ? after->height() : 0);
    const int length = t.x1 - t.x0;
    if (t.height() > kOutlineHeight * reach) continue;
    const bool continuous = t.moving_columns >= kPassingCover * length;
    // Reached from the body's height with all that moves in its columns
    // (a near figure's legs may be a component of their own), asked only
    // of a stretch that reaches beyond the component's own.
    auto beyond_body = [&]() {
      const int body_rows =
          std::max(before ? grid.moving_rows(before->x0, before->x1) : 0,
                   after ? grid.moving_rows(after->x0, after->x1) : 0);
      return length >= kPassingReach * body_rows;
    };
    if (continuous && length >= kLeastPassing &&
        length >= kPassingReach * reach && beyond_body()) {
      // Each body keeps a column of it, as it keeps a block beyond its
      // moving ones for motion too faint to move a block.
      if (before) cuts.push_back(t.x0 + 1);
      if (after) cuts.push_back(t.x1 - 1);
      division.passing.emplace_back(t.x0, t.x1);
      continue;
    }
    if (!before || !after) continue;
    const Stretch &smaller =
        before->height() <= after->height() ? *before : *after;
    const int shorter = smaller.height();
    const bool body_beside =
        t.blocks == 0 && shorter >= kBesideHeight * reach &&
        smaller.x1 - smaller.x0 >= kBodyWidth * smaller.height();
    if (shorter < kAlikeHeight * reach && !body_beside) continue;
    // Two legs are alike too, but the body they bear stands over the gap
    // between them (in a component of its own where it barely moves): two
    // movers have nothing over it as far up again as they are tall.
    const int top = std::min(before->y0, after->y0);
    const int bottom = std::max(before->y1, after->y1);
    if (grid.clear_columns(t.x0, t.x1, top - reach, bottom) >= kLeastGapColumns)
      cuts.push_back(t.x0 + length / 2);
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  return division;
}

// Drops the cuts that would leave a part without moving blocks (count per
// column from x0, as for stretches_of()).
void drop_empty_parts(int x0, const std::vector<int> &count,
                      std::vector<int> &cuts) {
  const int x1 = x0 + static_cast<int>(count.size());
  auto moving_in = [&](int from, int to) {
    int n = 0;
    for (int x = std::max(from, x0); x < std::min(to, x1); x++)
      n += count[x - x0];
    return n;
  };
  std::vector<int> kept;
  int from = x0;
  for (size_t i = 0; i < cuts.size(); i++) {
    if (moving_in(from, cuts[i]) == 0) continue;
    kept.push_back(cuts[i]);
    from = cuts[i];
  }
  // The last part empty: its columns go to the one before.
  if (!kept.empty() && moving_in(kept.back(), x1) == 0) kept.pop_back();
  cuts.swap(kept);
}

}  // namespace

void BlockGrid::divide_components() {
  const int least_blocks = least_mover_blocks();
  const DivisionScale scale{
      least_blocks, std::max(kThinColumnBlocks, (kThinColumnBlocks * blocks_x_ +
                                                 kReferenceBlocks / 2) /
                                                    kReferenceBlocks)};
  const size_t n_components = components_.size();
  // Only a component with a mover's blocks and room for two is looked at.
  auto examined = [&](const BlockComponent &comp) {
    return comp.moving_blocks >= least_blocks &&
           comp.active_x1 - comp.active_x0 >= 2 * kLeastGapColumns + 2;
  };
  if (std::none_of(components_.begin(), components_.end(), examined)) return;
  // The runs of each component, in order of component.
  DivisionScratch &d = division_scratch_;
  d.first.assign(n_components + 1, 0);
  for (int c : run_component_) d.first[c + 1]++;
  for (size_t c = 0; c < n_components; c++) d.first[c + 1] += d.first[c];
  d.runs_of.resize(runs_.size());
  d.next.assign(d.first.begin(), d.first.end() - 1);
  for (size_t i = 0; i < runs_.size(); i++)
    d.runs_of[d.next[run_component_[i]]++] = static_cast<int>(i);
  for (size_t c = 0; c < n_components; c++) {
    const BlockComponent comp = components_[c];
    if (!examined(comp)) continue;
    const int x0 = comp.active_x0, width = comp.active_x1 - comp.active_x0;
    column_profile(d.runs_of.data() + d.first[c], d.first[c + 1] - d.first[c],
                   x0, width, d.count, d.top, d.bottom);
    ComponentDivision division =
        division_of(stretches_of(x0, d.count, d.top, d.bottom, scale), *this);
    drop_empty_parts(x0, d.count, division.cuts);
    if (!division.cuts.empty())
      split_component(static_cast<int>(c), division, d.runs_of, d.first[c],
                      d.first[c + 1]);
  }
}

void BlockGrid::column_profile(const int *runs, int n_runs, int x0, int width,
                               std::vector<int> &count, std::vector<int> &top,
                               std::vector<int> &bottom) {
  // Counted a word of columns at a time in bit planes (plane k holds bit k
  // of each column's count), and each column's first and last rows found
  // once: the runs come row by row.
  const int x1 = x0 + width, w0 = x0 / 64, n_words = (x1 - 1) / 64 - w0 + 1;
  int n_planes = 1;
  while ((1 << n_planes) <= blocks_y_) n_planes++;
  std::vector<uint64_t> &planes = division_scratch_.planes;
  planes.assign(static_cast<size_t>(n_planes + 1) * n_words, 0);
  uint64_t *seen = planes.data() + static_cast<size_t>(n_planes) * n_words;
  count.assign(width, 0);
  top.assign(width, blocks_y_);
  bottom.assign(width, 0);
  auto each_word = [&](const Run &run, auto &&use) {
    const uint64_t *moving = mover_row(run.y);
    const int from = std::max(run.x0, x0), to = std::min(run.x1, x1);
    for (int w = from / 64; from < to && w <= (to - 1) / 64; w++)
      if (const uint64_t bits = moving[w] & columns_in_word(w, from, to))
        use(w - w0, bits);
  };
  for (int k = 0; k < n_runs; k++) {
    const Run &run = runs_[runs[k]];
    each_word(run, [&](int i, uint64_t bits) {
      for (uint64_t carry = bits, *plane = planes.data() + i; carry;
           plane += n_words) {
        const uint64_t next = *plane & carry;
        *plane ^= carry;
        carry = next;
      }
      for (uint64_t fresh = bits & ~seen[i]; fresh; fresh &= fresh - 1)
        top[64 * (i + w0) + __builtin_ctzll(fresh) - x0] = run.y;
      seen[i] |= bits;
    });
  }
  std::fill(seen, seen + n_words, 0);
  for (int k = n_runs - 1; k >= 0; k--) {
    const Run &run = runs_[runs[k]];
    each_word(run, [&](int i, uint64_t bits) {
      for (uint64_t fresh = bits & ~seen[i]; fresh; fresh &= fresh - 1)
        bottom[64 * (i + w0) + __builtin_ctzll(fresh) - x0] = run.y + 1;
      seen[i] |= bits;
    });
  }
  for (int x = x0; x < x1; x++) {
    const int i = x / 64 - w0, b = x % 64;
    int n = 0;
    for (int p = 0; p < n_planes; p++)
      n |= static_cast<int>(
               (planes[static_cast<size_t>(p) * n_words + i] >> b) & 1)
           << p;
    count[x - x0] = n;
  }
}

int BlockGrid::clear_columns(int x0, int x1, int y0, int y1) const {
  x0 = std::max(0, x0);
  x1 = std::min(blocks_x_, x1);
  if (x0 >= x1) return 0;
  int clear = 0;
  for (int w = x0 / 64; w <= (x1 - 1) / 64; w++) {
    const uint64_t columns = columns_in_word(w, x0, x1);
    uint64_t moves = 0;
    for (int y = std::max(0, y0); y < std::min(blocks_y_, y1); y++)
      moves |= mover_row(y)[w] & columns;
    clear += popcount(columns & ~moves);
  }
  return clear;
}

int BlockGrid::moving_rows(int x0, int x1) const {
  x0 = std::max(0, x0);
  x1 = std::min(blocks_x_, x1);
  auto moves = [&](int y) {
    for (int w = x0 / 64; w <= (x1 - 1) / 64; w++)
      if (mover_row(y)[w] & columns_in_word(w, x0, x1)) return true;
    return false;
  };
  if (x0 >= x1) return 0;
  int top = 0, bottom = blocks_y_;
  while (top < bottom && !moves(top)) top++;
  while (bottom > top && !moves(bottom - 1)) bottom--;
  return bottom - top;
}

void BlockGrid::split_component(int c, const ComponentDivision &division,
                                const std::vector<int> &runs_of, int begin,
                                int end) {
  const std::vector<int> &cuts = division.cuts;
  // Part p holds columns [cuts[p - 1], cuts[p]); the first keeps c's index.
  const int first_new = static_cast<int>(components_.size());
  components_.resize(components_.size() + cuts.size());
  std::vector<bool> started(cuts.size() + 1, false);
  for (int k = begin; k < end; k++) {
    for (int i = runs_of[k]; i >= 0;) {
      const size_t p = static_cast<size_t>(
          std::upper_bound(cuts.begin(), cuts.end(), runs_[i].x0) -
          cuts.begin());
      const int part = p == 0 ? c : first_new + static_cast<int>(p) - 1;
      int rest_index = -1;
      if (p < cuts.size() && runs_[i].x1 > cuts[p]) {
        // The rest of the run lies in the next parts.
        Run rest = runs_[i];
        rest.x0 = cuts[p];
        rest_index = rest.parent = static_cast<int>(runs_.size());
        runs_[i].x1 = cuts[p];
        runs_.push_back(rest);
        run_component_.push_back(part);
      }
      run_component_[i] = part;
      const BlockComponent piece = run_piece(runs_[i]);
      if (started[p])
        components_[part].take_in(piece);
      else
        components_[part] = piece;
      started[p] = true;
      i = rest_index;
    }
  }
  for (size_t p = 0; p <= cuts.size(); p++) {
    BlockComponent &part =
        components_[p == 0 ? c : first_new + static_cast<int>(p) - 1];
    // Within the block beyond its moving ones that it is measured in.
    part.divided_left = p > 0 && part.active_x0 <= cuts[p - 1] + 1;
    part.divided_right = p < cuts.size() && part.active_x1 >= cuts[p] - 1;
    for (const std::pair<int, int> &passing : division.passing)
      if (part.active_x0 >= passing.first && part.active_x1 <= passing.second)
        part.band = true;
  }
}

}  // namespace reldisp
