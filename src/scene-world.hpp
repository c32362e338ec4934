// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The synthetic scene's world, apart from how it is rendered: the figures
// (their bodies and where each scenario puts them at a time), the crowd's
// tape and shadows, the cameras, and the brightness the exposure gives.
// The renderer casts rays into it and the truth projects its outlines.

#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "lens.hpp"
#include "reldisp-scene.h"

namespace reldisp::scene {

constexpr double kPi = 3.14159265358979323846;
constexpr double kCameraHeight = 1.3;  // metres above the floor
constexpr double kWallDepth = 6.0;     // metres
constexpr double kCrowdWallDepth = 12.0;
constexpr double kDeg = kPi / 180.0;

// Figure geometry in its own plane: s across (m, + to the image right), y up
// from the floor (m).
constexpr double kTorsoHalfWidth = 0.15;
constexpr double kShoulderS = 0.17, kShoulderY = 1.42;
constexpr double kArmLength = 0.55, kArmRadius = 0.045;
constexpr double kHeadY = 1.6, kHeadRadius = 0.11;
// The rectangle of a figure's plane that holds every body part, with arms at
// any angle: |s| <= kFigureReach, 0 <= y <= kFigureTop.
constexpr double kFigureReach = kShoulderS + kArmLength + kArmRadius;
constexpr double kFigureTop = kShoulderY + kArmLength + kArmRadius;
constexpr double kLowestHand = kShoulderY - kArmLength - kArmRadius;
static_assert(kFigureTop > kHeadY + kHeadRadius &&
                  kFigureReach > kTorsoHalfWidth && kLowestHand > 0.0,
              "the rectangle holds the head, torso and arms; legs start "
              "at the floor");
// Beyond rounding: a point this far outside a part's bounds is outside it.
constexpr double kBoundsSlack = 1e-9;

struct Vec3 {
  double x, y, z;
};

struct Figure {
  double x, z;          // centre on the floor, metres
  double yaw;           // rotation of the figure's plane about the vertical
  double arm_angle[2];  // outward from hanging, [0] the -s arm, [1] the +s arm
};

// What ray casting needs of a figure, computed once per frame.
struct FigureGeometry {
  Figure figure;
  double cos_yaw, sin_yaw;
  double arm[2][4];         // shoulder and hand: ax, ay, bx, by
  double arm_bounds[2][4];  // s0, s1, y0, y1 of each arm's capsule
};

struct Camera {
  Vec3 position;
  double yaw;  // toward +X is positive
  double cos_yaw, sin_yaw;
  double focal;
  double cx, cy;
  reldisp::Lens lens;  // its radial distortion about (cx, cy)
};

// The crowd's tape: a strip of kBandHalfHeight each side of a line at
// kBandY that ripples up and down, in the plane z = kBandDepth, over
// |x| <= kBandHalfLength.
constexpr double kBandDepth = 3.5;
constexpr double kBandY = 1.9;
constexpr double kBandHalfHeight = 0.025;
constexpr double kBandHalfLength = 5.0;
constexpr double kBandRipple = 0.06;  // the most the line moves, m

// The tape's centre line at x (m along it) and time t (s).
double band_centre(double x, double t);

// A figure's shadow on the floor: an ellipse in front of it and to its
// right (a light high behind the figures), darkening the floor by
// kShadowDepth inside a soft rim of kShadowRim.
constexpr double kShadowOffsetX = 0.1, kShadowOffsetZ = -0.2;
constexpr double kShadowRadiusX = 0.22, kShadowRadiusZ = 0.2;
constexpr double kShadowDepth = 0.45, kShadowRim = 0.15;

// What besides the figures a scenario shows.
struct Scenery {
  double wall_depth = kWallDepth;
  bool floor = false;  // a textured floor below the wall, with shadows
  bool band = false;   // the tape
  double t = 0.0;      // for the tape's ripple
};

Scenery scenery_at(const ReldispSceneParams &p, double t);

// Whether (s, y) lies within r of the segment from (ax, ay) to (bx, by).
inline bool in_capsule(double s, double y, double ax, double ay, double bx,
                       double by, double r) {
  const double vx = bx - ax, vy = by - ay;
  const double len2 = vx * vx + vy * vy;
  double k = ((s - ax) * vx + (y - ay) * vy) / len2;
  k = std::clamp(k, 0.0, 1.0);
  const double dx = s - (ax + k * vx), dy = y - (ay + k * vy);
  return dx * dx + dy * dy <= r * r;
}

// Ray casting's view of a figure, computed once per frame.
FigureGeometry geometry_of(const Figure &f);
// 0 outside; otherwise a body part: 1 legs, 2 torso, 3 head, 4 arms.
// Inline: ray casting asks it for every sample of every pixel.
inline int body_part(const FigureGeometry &g, double s, double y) {
  if (y < 0.0 || y > kFigureTop + kBoundsSlack) return 0;
  if (y > kHeadY - kHeadRadius &&
      s * s + (y - kHeadY) * (y - kHeadY) <= kHeadRadius * kHeadRadius)
    return 3;
  for (int side = 0; side < 2; side++) {
    const double *a = g.arm[side], *bounds = g.arm_bounds[side];
    if (s < bounds[0] || s > bounds[1] || y < bounds[2] || y > bounds[3])
      continue;
    if (in_capsule(s, y, a[0], a[1], a[2], a[3], kArmRadius)) return 4;
  }
  if (std::fabs(s) <= kTorsoHalfWidth && y >= 0.85 && y <= 1.45) return 2;
  if (std::fabs(s) <= 0.05 && y > 1.45 && y <= 1.52) return 2;
  if (y >= 0.0 && y < 0.86 && std::fabs(std::fabs(s) - 0.08) <= 0.06) return 1;
  return 0;
}

// The figures of the scenario at time t (s), into out (room for
// RELDISP_SCENE_MAX_FIGURES); returns how many.
int figures_at(const ReldispSceneParams &p, double t, Figure *out);

Camera camera_for(const ReldispSceneParams &p, int view, int width, int height);
// World point to image; false when behind the camera.
bool project(const Camera &c, const Vec3 &w, double &u, double &v);
// The point s across a figure's plane, y above the floor.
Vec3 figure_point(const Figure &f, double s, double y);

// Points along the edge of a figure's shadow: where the floor stops
// darkening, so they bound the shadow's pixels and hold its extremities.
template <typename Visit>
void shadow_edge(const Figure &f, Visit visit) {
  constexpr int kSamples = 96;
  for (int k = 0; k < kSamples; k++) {
    const double a = 2 * kPi * k / kSamples;
    visit(Vec3{f.x + kShadowOffsetX + kShadowRadiusX * std::cos(a), 0.0,
               f.z + kShadowOffsetZ + kShadowRadiusZ * std::sin(a)});
  }
}

// The exposure's gain at time t: 1 without flicker.
double brightness_at(const ReldispSceneParams &p, double t);

// Points along a figure's silhouette (and its shadow's edge) in the
// world: where its extremities in a picture lie.
std::vector<Vec3> outline_of(const Figure &f, bool shadow);

}  // namespace reldisp::scene
