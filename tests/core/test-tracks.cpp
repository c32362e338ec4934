// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Objects followed from frame to frame: a settled track refuses a depth
// its mover cannot have reached, one whose depth is in doubt does not, and
// a mover that pauses is held at its depth.

#include <glib.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "filled-frames.hpp"
#include "object-tracker.hpp"
#include "objects.hpp"
#include "reldisp-core.h"

namespace {

using filled::analyse_frames;
using filled::default_params;
using filled::Fill;
using filled::FilledFrame;

// A flat body with an arm on each side, at disparity 30, that moves in
// place: every piece changes brightness every frame.  At frame `stop`
// each view shows one arm still, the outer one (the left view's right
// arm, the right view's left one), as an arm at the end of its swing can
// move enough in one view only: each view's extremity on that side is
// then the body's, and both pairs read 10.  With `moves_in`, the body and
// its arms are at disparity 10 from that frame on instead: a mover in
// front.
std::vector<FilledFrame> body_with_arms(int frames, int stop, bool moves_in) {
  std::vector<FilledFrame> out;
  constexpr int x = 140, arm = 20;
  for (int i = 0; i < frames; i++) {
    const int d = moves_in && i >= stop ? 10 : 30;
    auto pieces = [i](int at, bool still_left, bool still_right) {
      auto level = [](int frame) {
        return static_cast<uint8_t>(130 + 30 * (frame % 3));
      };
      return std::vector<Fill>{
          {at - arm, at, 40, 160, level(still_left ? i - 1 : i)},
          {at, at + 40, 40, 160, level(i)},
          {at + 40, at + 40 + arm, 40, 160, level(still_right ? i - 1 : i)}};
    };
    const bool misread = !moves_in && i == stop;
    out.push_back({pieces(x, false, misread), pieces(x - d, misread, false)});
  }
  return out;
}

// A disparity that a settled track's mover cannot have reached in a frame
// is refused, not reported; when it stays, it is reported from the next
// frame on.
void test_depth_jump_refused() {
  constexpr int kFrames = 16, kStop = 10;
  for (bool moves_in : {false, true}) {
    const std::vector<ReldispResult> results =
        analyse_frames(body_with_arms(kFrames, kStop, moves_in));
    for (int i = 2; i < kFrames; i++) {
      const ReldispResult &r = results[i];
      if (i == kStop) {
        // Where the mover came in, the frame difference mixes it with
        // what was there: its views' regions differ and are not paired.
        if (moves_in) {
          for (uint32_t k = 0; k < r.n_objects; k++)
            g_assert_false(r.objects[k].valid);
          continue;
        }
        g_assert_cmpuint(r.n_objects, ==, 1);
        g_assert_false(r.objects[0].valid);
        g_assert_cmpfloat(r.objects[0].confidence, ==, 0.0);
        continue;
      }
      g_assert_cmpuint(r.n_objects, ==, 1);
      g_assert_true(r.objects[0].valid);
      g_assert_cmpfloat_with_epsilon(r.objects[0].raw_disparity,
                                     moves_in && i > kStop ? 10.0 : 30.0, 0.5);
    }
  }
}

// A textured block at disparity 10 that steps back and forth in place
// for `moving` frames (or walks across at 8 px a frame), then stands
// still for `still` frames.
std::vector<FilledFrame> pausing_mover(int moving, int still, bool walks) {
  std::vector<FilledFrame> out;
  int x = 140;
  for (int i = 0; i < moving + still; i++) {
    if (i < moving) x = walks ? 40 + 8 * i : 140 + 4 * (i % 2);
    Fill left{x, x + 30, 60, 140, 120, 7};
    Fill right{x - 10, x + 20, 60, 140, 120, 7};
    out.push_back({{left}, {right}});
  }
  return out;
}

// A mover that stops where it was measured (a waving arm at the turn of
// its wave, whose two differenced frames show it in one place) is held:
// listed, not valid, at its measured depth and id, for hold_time; one
// that was walking across is not, and with hold_time 0 nothing is.
void test_held_through_a_pause() {
  constexpr int kMoving = 12, kStill = 30;
  ReldispParams p = default_params();
  const int hold_frames = static_cast<int>(p.hold_time * 30.0);
  g_assert_cmpint(hold_frames, >, 2);
  const std::vector<ReldispResult> held =
      analyse_frames(pausing_mover(kMoving, kStill, false), p);
  const ReldispResult &last_measured = held[kMoving - 1];
  g_assert_cmpuint(last_measured.n_objects, ==, 1);
  g_assert_true(last_measured.objects[0].valid);
  g_assert_cmpuint(last_measured.objects[0].held, ==, 0);
  const uint32_t id = last_measured.objects[0].id;
  // The difference of the first still frame still shows the last step.
  int held_frames = 0;
  for (int i = kMoving + 1; i < kMoving + kStill; i++) {
    const ReldispResult &r = held[i];
    for (uint32_t k = 0; k < r.n_objects; k++)
      g_assert_false(r.objects[k].valid);
    if (r.n_objects == 0) continue;
    g_assert_cmpuint(r.n_objects, ==, 1);
    const ReldispObject &o = r.objects[0];
    g_assert_cmpuint(o.id, ==, id);
    g_assert_cmpuint(o.held, >, 0);
    g_assert_cmpfloat_with_epsilon(o.disparity, 10.0, 0.5);
    g_assert_true(std::isfinite(o.relative_distance));
    g_assert_cmpfloat(o.confidence, ==, 0.0);
    held_frames++;
  }
  g_test_message("held in %d frames, hold_time %d frames", held_frames,
                 hold_frames);
  // Held from the first frame without its measurement to hold_time, within
  // a frame either way.
  g_assert_cmpint(std::abs(held_frames - hold_frames), <=, 2);
  for (int i = kMoving + hold_frames + 3; i < kMoving + kStill; i++)
    g_assert_cmpuint(held[i].n_objects, ==, 0);

  // Measured in its last moving frame, then nothing at all.
  auto assert_not_held = [&](bool walks, const ReldispParams &params) {
    const std::vector<ReldispResult> r =
        analyse_frames(pausing_mover(kMoving, kStill, walks), params);
    g_assert_true(r[kMoving - 1].n_objects == 1 &&
                  r[kMoving - 1].objects[0].valid);
    for (int i = kMoving + 1; i < kMoving + kStill; i++)
      g_assert_cmpuint(r[i].n_objects, ==, 0);
  };
  assert_not_held(true, p);
  p.hold_time = 0.0;
  assert_not_held(false, p);
}

constexpr int kTrackedWidth = 320;
constexpr double kFrameSeconds = 1.0 / 30.0;

// Frames of hand-made objects through a tracker, 30 a second, both cameras
// exposing together.
class TrackedFrames {
 public:
  explicit TrackedFrames(const ReldispParams &params = default_params())
      : params_(params) {}

  // A mover whose left view's box is [x0, x1) by [y0, y1), both pairs at
  // disparity d, as the tracker gets it: valid, not yet its track's.
  ReldispObject next(double x0, double x1, double y0, double y1, double d) {
    ReldispObject o;
    std::memset(&o, 0, sizeof(o));
    o.left.motion = o.right.motion = 1;
    o.left.x0 = x0;
    o.left.x1 = x1;
    o.right.x0 = x0 - d;
    o.right.x1 = x1 - d;
    o.left.y0 = o.right.y0 = y0;
    o.left.y1 = o.right.y1 = y1;
    o.leftmost_disparity = o.rightmost_disparity = d;
    o.leftmost_valid = o.rightmost_valid = 1;
    reldisp::measure_pairs(params_, kTrackedWidth, o);
    const bool doubtful = false;
    frame_++;
    const double now = frame_ * kFrameSeconds;
    const reldisp::ExposureTimes times{
        {now, now}, {now - kFrameSeconds, now - kFrameSeconds}};
    tracker_.update(params_, kTrackedWidth, std::llround(now * 1e9), times, &o,
                    &doubtful, 1, alignment_);
    return o;
  }

 private:
  ReldispParams params_;
  reldisp::ObjectTracker tracker_;
  ReldispAlignment alignment_{};
  int frame_ = 0;
};

// A walker's track taken over by another mover beside it, at another
// depth, on the allowance for a turn (the box moved as far as the
// disparity changed): its depth is in doubt, and the new mover is not
// refused the next frame for being off it.  In the crowd a walker's track
// at 16.2 px took the far figure's arm at 5.5 px and refused it the next
// frame.
//
// In the paper's mode (separate_objects off) the one object is the whole
// picture's motion, whose depth jumps between movers' extremities: its
// track refuses the jump as before.
void test_depth_in_doubt_refuses_nothing() {
  for (const bool separate : {true, false}) {
    ReldispParams params = default_params();
    params.separate_objects = separate;
    TrackedFrames frames(params);
    uint32_t walker = 0;
    for (int i = 0; i < 8; i++) {
      const ReldispObject o = frames.next(140, 170, 60, 140, 20.0);
      g_assert_true(o.valid);
      walker = o.id;
    }
    // 18 px to the left, within the track's columns' reach: the turn's
    // allowance (18 px) takes a change of 15 px.
    const ReldispObject taken = frames.next(128, 146, 60, 140, 5.0);
    g_assert_cmpuint(taken.id, ==, walker);
    g_assert_true(taken.valid);
    const ReldispObject after = frames.next(128, 146, 60, 140, 5.0);
    g_test_message("separate objects %d, the frame after: valid %d", separate,
                   after.valid);
    if (!separate) {
      g_assert_false(after.valid);
      continue;
    }
    for (int i = 0; i < 4; i++) {
      const ReldispObject o =
          i == 0 ? after : frames.next(128, 146, 60, 140, 5.0);
      g_assert_true(o.valid);
      g_assert_cmpfloat_with_epsilon(o.raw_disparity, 5.0, 1e-9);
    }
  }
}

// The settled track's refusal still stands where its depth was borne
// out: the same jump without the turn, on the track's own columns, is
// refused for a frame.
void test_settled_depth_refuses_a_jump() {
  TrackedFrames frames;
  for (int i = 0; i < 8; i++)
    g_assert_true(frames.next(140, 170, 60, 140, 20.0).valid);
  g_assert_false(frames.next(140, 170, 60, 140, 5.0).valid);
  g_assert_true(frames.next(140, 170, 60, 140, 5.0).valid);
}

}  // namespace

int main(int argc, char **argv) {
  g_test_init(&argc, &argv, nullptr);
  g_test_add_func("/tracks/depth-jump-refused", test_depth_jump_refused);
  g_test_add_func("/tracks/held-through-a-pause", test_held_through_a_pause);
  g_test_add_func("/tracks/depth-in-doubt-refuses-nothing",
                  test_depth_in_doubt_refuses_nothing);
  g_test_add_func("/tracks/settled-depth-refuses-a-jump",
                  test_settled_depth_refuses_a_jump);
  return g_test_run();
}
