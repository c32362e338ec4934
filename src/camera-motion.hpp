// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Per-camera motion: |Y(t) - Y(t-1)|, Gaussian filter, threshold, and the
// sub-pixel box of each separate moving region.  A coarse pass over the whole
// frame (4x4 block sums of the difference, taken while the frame is copied
// as the next reference) finds where anything moves; the full-resolution
// filter, threshold and projections then run only there.

#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "reldisp-core.h"

namespace reldisp {

struct MotionSettings {
  double blur_sigma;
  int threshold;  // 0 = automatic
  double noise_factor;
  int min_pixels;
  int border_margin;
  int min_area;        // moving pixels a region needs to be reported
  int merge_distance;  // px: regions closer than this are one region
  bool single_region;  // all motion is one region (the paper's method)
};

// Side of the coarse pass's blocks, in pixels.
constexpr int kBlockSize = 4;
// Regions at least this wide and tall are filtered at full resolution only
// in bands of kBandWidth along their edges (deeper when the extremity lies
// further in).
constexpr int kBandedMinimum = 96;
constexpr int kBandWidth = 16;

// More regions than this in one camera are noise or texture, not objects:
// the largest are kept.
constexpr int kMaxRegions = RELDISP_MAX_REGIONS;

class CameraMotion {
 public:
  void reset();
  bool has_reference() const { return have_reference_; }
  int width() const { return width_; }
  int height() const { return height_; }

  // Throws std::bad_alloc; the frame was validated by the caller.  With
  // borrow, the frame itself becomes the reference: the caller keeps it
  // unchanged until the camera's next frame; else it is copied.
  void store_reference(const ReldispPlane &frame, bool borrow);

  // Differences frame against the stored reference (same size), fills out
  // with the whole camera's motion (the union of the regions) and regions
  // with each region, left to right, and makes frame the new reference
  // (borrowed or copied, as above).  mask, when not null, receives 255 for
  // moving pixels and 0 elsewhere.
  void analyse(const ReldispPlane &frame, const MotionSettings &settings,
               bool borrow, ReldispCameraMotion &out,
               std::vector<ReldispRegion> &regions, uint8_t *mask,
               int mask_stride);

  // Whether the reference is borrowed memory other than frame's (which
  // the caller is then free to let go of).
  bool borrows_other_than(const uint8_t *frame) const {
    return have_reference_ && reference_borrowed_ && reference_data_ != frame;
  }
  // Copies a borrowed reference into the camera's own memory.  Throws
  // std::bad_alloc.
  void own_reference();

  // Asks for the rows the noise estimate of analyse(frame) reads, so that
  // they load while other work goes on.
  void prefetch_noise_samples(const ReldispPlane &frame) const;

 private:
  struct NoiseEstimate {
    double gain;       // current / reference brightness
    uint16_t gain_q8;  // the same in 1/256
    double sigma;      // of the compensated difference, grey levels
    double shift;      // its median signed value, grey levels
  };
  // A connected set of grown moving blocks: its box in blocks, [x0, x1) x
  // [y0, y1), and the box of the moving blocks themselves inside it.
  struct Component {
    int x0, y0, x1, y1;
    int active_x0, active_y0, active_x1, active_y1;
    void take_in(const Component &o);
  };
  // A component's box in pixels; shared when another component's box
  // overlaps it, so that pixels must be told apart by their block's label.
  struct PixelBox {
    int x0, y0, x1, y1;
    bool shared;
  };
  struct Thresholds {
    uint16_t filtered_q8;
    uint8_t raw_minimum;
  };

  void prepare_kernel(double sigma);
  // The reference is data (the caller's when borrowed, else reference_).
  void set_reference(const uint8_t *data, ptrdiff_t stride, bool borrowed);
  int noise_sample_step() const;  // rows
  NoiseEstimate estimate_noise(const ReldispPlane &frame) const;
  double automatic_threshold(double noise_sigma, double noise_factor) const;
  // copy: the frame is copied into next_reference_ on the way.
  void coarse_pass(const ReldispPlane &frame, uint16_t gain_q8,
                   double block_threshold, bool copy);
  void find_components(int merge_blocks, bool single_region);
  // Filters, thresholds and projects columns [x0, x1) and rows [y0, y1) of
  // a component's box: column sums go to column_count/column_mass (indexed
  // from x0), row sums to row_count/row_mass (from y0) unless those are
  // null.  Returns the moving pixels.
  uint32_t project_box(const ReldispPlane &frame, const PixelBox &box,
                       int label, int x0, int x1, int y0, int y1,
                       uint16_t gain_q8, Thresholds thresholds, uint8_t *mask,
                       int mask_stride, uint16_t *column_count,
                       uint32_t *column_mass, int32_t *row_count,
                       float *row_mass);
  // The same for a large box, only in bands along its four edges, as deep
  // as its extremities need; returns the moving pixels as estimated from
  // the coarse pass.
  uint32_t project_bands(const ReldispPlane &frame, const PixelBox &box,
                         int label, const MotionSettings &settings,
                         uint16_t gain_q8, Thresholds thresholds);
  // The area of a component's moving blocks inside each pixel box
  // [x0, x1) x [y0, y1) given as {x0, x1, y0, y1} (at most two), in one
  // walk over its runs.
  void moving_block_areas(int label, const int (*rects)[4], int n_rects,
                          uint64_t *areas) const;
  // The same for every region's moving blocks in one box.
  uint64_t moving_block_area(const int (&rect)[4]) const;
  bool measure_component(const ReldispPlane &frame, const PixelBox &box,
                         int label, const MotionSettings &settings,
                         uint16_t gain_q8, Thresholds thresholds, uint8_t *mask,
                         int mask_stride, ReldispRegion &region);

  bool have_reference_ = false;
  int width_ = 0;
  int height_ = 0;
  // The previous frame: the caller's (borrowed) or in reference_.  When
  // frames are copied, the current one goes into next_reference_ and the
  // two are swapped after each frame.
  const uint8_t *reference_data_ = nullptr;
  ptrdiff_t reference_stride_ = 0;
  bool reference_borrowed_ = false;
  std::vector<uint8_t> reference_;
  std::vector<uint8_t> next_reference_;

  // The separable filter in fixed point: horizontal weights sum to 256, the
  // vertical ones to 64, so every intermediate fits 16 bits and the filtered
  // difference comes out in 1/256 grey levels.
  double kernel_sigma_ = -1.0;
  int radius_ = 0;
  std::vector<uint16_t> kernel_h_;
  std::vector<uint16_t> kernel_v_;
  double kernel_energy_ = 1.0;  // sum of squared 2D weights (as fractions)

  // The coarse grid: which blocks move, their components.
  int blocks_x_ = 0;
  int blocks_y_ = 0;
  int block_words_ = 0;  // 64-bit words per row of blocks
  // The moving blocks as bits, 64 to a word, a row of blocks at a time.
  std::vector<uint64_t> moving_bits_;
  const uint64_t *moving_row(int by) const {
    return moving_bits_.data() + static_cast<size_t>(by) * block_words_;
  }
  std::vector<uint8_t> row_moves_;  // per block row: any block moves
  // The moving blocks grown along rows and columns; scratch for the
  // growing.
  std::vector<uint64_t> row_bits_;
  std::vector<uint64_t> grown_bits_;
  std::vector<uint64_t> shift_scratch_;
  struct Run {
    int y, x0, x1;  // [x0, x1) in blocks
    int parent;
  };
  std::vector<Run> runs_;
  std::vector<int> run_component_;
  std::vector<int> scratch_index_;
  std::vector<int> scratch_merge_;
  std::vector<int> scratch_renumber_;
  std::vector<Component> components_;
  std::vector<PixelBox> boxes_;
  std::vector<uint16_t> pixel_labels_;
  std::vector<int> order_;

  // Scratch reused across frames so the hot path does not allocate.
  std::vector<uint8_t> raw_ring_;  // (2r + 1) padded rows of |difference|
  std::vector<uint16_t> ring_;     // (2r + 1) horizontally filtered rows
  std::vector<uint16_t> filtered_row_;
  std::vector<uint8_t> mask_row_;
  std::vector<uint16_t> column_count16_;
  std::vector<uint16_t> band_count16_;  // column sums of row bands, unused
  std::vector<uint32_t> band_mass32_;
  std::vector<uint32_t> band_row_mass32_;
  std::vector<uint32_t> column_mass32_;
  std::vector<int32_t> column_count_;
  std::vector<float> column_mass_;
  std::vector<int32_t> row_count_;
  std::vector<float> row_mass_;
};

// Gives m a region's box, borders and moving pixels (motion = 1); the
// camera-wide fields are left as they are.
void set_motion_box(ReldispCameraMotion &m, const ReldispRegion &region);

// The box around regions[0, n) (n >= 1), with the border flags of the
// regions that bound it and their moving pixels summed.
ReldispRegion region_union(const ReldispRegion *regions, size_t n);

// The filter's radius and its weights quantised to the given sum.
int filter_radius(double sigma);
std::vector<uint16_t> filter_weights(double sigma, int sum);

// Sub-pixel extremities of a profile.  count[i] is the number of moving pixels
// in column (row) i, mass[i] the sum of their filtered differences.  Returns
// false when no entry reaches min_pixels.  first/last are the integer
// extremities, lo/hi the refined edges in [i, i + 1) coordinates.
bool profile_extremities(const int32_t *count, const float *mass, int n,
                         int min_pixels, int search_radius, int &first,
                         int &last, double &lo, double &hi);

}  // namespace reldisp
