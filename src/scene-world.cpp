// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The synthetic scene's world: the figures' bodies and choreography, the
// tape, the cameras and the exposure (scene-world.hpp).

#include "scene-world.hpp"

#include <algorithm>
#include <array>
#include <cstdint>

#include "scene-noise.hpp"

namespace reldisp::scene {

namespace {

using reldisp::scene_noise::splitmix;
using reldisp::scene_noise::unit;

void arm_ends(const Figure &f, int side, double &ax, double &ay, double &bx,
              double &by) {
  const double sign = side == 0 ? -1.0 : 1.0;
  ax = sign * kShoulderS;
  ay = kShoulderY;
  bx = ax + sign * kArmLength * std::sin(f.arm_angle[side]);
  by = ay - kArmLength * std::cos(f.arm_angle[side]);
}

double triangle(double phase) {
  const double p = phase - std::floor(phase);
  return p < 0.5 ? 2 * p : 2 - 2 * p;
}

// Arms swinging at their own pace about a mean angle (degrees).
Figure walker(double x, double z, double t, double rate, double phase) {
  const double a = (12 + 9 * std::sin(2 * kPi * rate * t + phase)) * kDeg;
  const double b = (12 + 9 * std::sin(2 * kPi * rate * t + phase + 1.3)) * kDeg;
  return {x, z, 0.0, {a, b}};
}

// Back and forth between -reach and reach metres over period seconds.
double pace(double t, double period, double phase, double reach) {
  return reach * (2 * triangle(t / period + phase) - 1);
}

int crowd_at(double t, Figure *out) {
  // Each lane beyond its view at either end: the figures enter and leave,
  // and near the edge one camera sees a figure the other does not yet.
  out[0] = walker(pace(t, 11.0, 0.0, 1.9), 1.5, t, 1.1, 0.0);
  out[1] = walker(pace(t, 9.0, 0.3, 2.5), 2.5, t, 1.3, 1.0);
  // Walking away and back, diagonally.
  out[2] = walker(-0.3 + pace(t, 10.0, 0.6, 0.6),
                  3.3 + 1.3 * triangle(t / 10.0 + 0.6), t, 0.9, 2.0);
  out[3] = walker(pace(t, 13.0, 0.5, 3.6), 5.0, t, 1.2, 3.0);
  out[4] = walker(pace(t, 16.0, 0.15, 4.4), 6.5, t, 1.0, 4.0);
  // Standing far off, waving.
  const double wave = (25 + 20 * std::sin(2 * kPi * 0.7 * t)) * kDeg;
  out[5] = {1.6, 8.0, 0.0, {8 * kDeg, wave}};
  // The farthest walker, passing behind the one at 6.5 m and in front of
  // the waving one.
  out[6] = walker(pace(t, 15.0, 0.85, 4.6), 7.0, t, 1.15, 5.0);
  return 7;
}

}  // namespace

double band_centre(double x, double t) {
  return kBandY + 0.04 * std::sin(2 * kPi * (x / 1.3 - 0.8 * t)) +
         0.02 * std::sin(2 * kPi * (x / 0.45 + 1.7 * t));
}

Scenery scenery_at(const ReldispSceneParams &p, double t) {
  Scenery s;
  s.t = t;
  if (p.scenario == RELDISP_SCENARIO_CROWD) {
    s.wall_depth = kCrowdWallDepth;
    s.floor = true;
    s.band = true;
  }
  return s;
}

FigureGeometry geometry_of(const Figure &f) {
  FigureGeometry g;
  g.figure = f;
  g.cos_yaw = std::cos(f.yaw);
  g.sin_yaw = std::sin(f.yaw);
  for (int side = 0; side < 2; side++) {
    const double *a = g.arm[side];
    arm_ends(f, side, g.arm[side][0], g.arm[side][1], g.arm[side][2],
             g.arm[side][3]);
    const double reach = kArmRadius + kBoundsSlack;
    g.arm_bounds[side][0] = std::min(a[0], a[2]) - reach;
    g.arm_bounds[side][1] = std::max(a[0], a[2]) + reach;
    g.arm_bounds[side][2] = std::min(a[1], a[3]) - reach;
    g.arm_bounds[side][3] = std::max(a[1], a[3]) + reach;
  }
  return g;
}

int figures_at(const ReldispSceneParams &p, double t, Figure *out) {
  switch (p.scenario) {
    case RELDISP_SCENARIO_WALK: {
      const double swing = (10 + 8 * std::sin(2 * kPi * 1.3 * t)) * kDeg;
      out[0] = {0.0, 0.7 + 1.0 * triangle(t / 6.0), 0.0, {swing, swing}};
      return 1;
    }
    case RELDISP_SCENARIO_ROTATE: {
      const double hang = (12 + 4 * std::sin(2 * kPi * 1.1 * t)) * kDeg;
      out[0] = {
          0.0, 1.0, 50 * kDeg * std::sin(2 * kPi * t / 4.0), {hang, hang}};
      return 1;
    }
    case RELDISP_SCENARIO_STAND: {
      const double wave = (20 + 14 * std::sin(2 * kPi * 0.9 * t)) * kDeg;
      out[0] = {0.0, p.distance, 0.0, {wave, 8 * kDeg}};
      return 1;
    }
    case RELDISP_SCENARIO_TWO: {
      const double a = (10 + 10 * std::sin(2 * kPi * 1.1 * t)) * kDeg;
      const double b = (15 + 10 * std::sin(2 * kPi * 0.8 * t + 2)) * kDeg;
      // Apart in the picture, so that each can be measured on its own.
      out[0] = {-0.45 + 0.12 * std::sin(2 * kPi * 0.2 * t),
                1.8 + 0.3 * std::sin(2 * kPi * t / 5.0),
                0.0,
                {a, a}};
      out[1] = {0.75 + 0.1 * std::sin(2 * kPi * 0.15 * t + 1),
                3.2 + 0.4 * std::sin(2 * kPi * t / 7.0 + 1),
                0.0,
                {b, b}};
      return 2;
    }
    case RELDISP_SCENARIO_CROSS: {
      // Walking sideways in opposite directions, the far one passing behind
      // the near one twice per 8 s period.
      const double a = (12 + 8 * std::sin(2 * kPi * 1.2 * t)) * kDeg;
      const double b = (12 + 8 * std::sin(2 * kPi * 0.9 * t + 1)) * kDeg;
      const double s = 2 * triangle(t / 8.0) - 1;
      out[0] = {-0.7 * s, 1.6, 0.0, {a, a}};
      out[1] = {1.2 * s, 3.2, 0.0, {b, b}};
      return 2;
    }
    case RELDISP_SCENARIO_SIDEWAYS: {
      // 1.2 m each way at 0.8 m/s: a turn every 1.5 s.
      const double swing = (12 + 8 * std::sin(2 * kPi * 1.3 * t)) * kDeg;
      out[0] = {0.6 * (2 * triangle(t / 3.0) - 1), 2.0, 0.0, {swing, swing}};
      return 1;
    }
    case RELDISP_SCENARIO_STILL:
      out[0] = {0.0, p.distance, 0.0, {8 * kDeg, 8 * kDeg}};
      return 1;
    case RELDISP_SCENARIO_CROWD:
      return crowd_at(t, out);
  }
  return 0;
}

Camera camera_for(const ReldispSceneParams &p, int view, int width,
                  int height) {
  Camera c;
  const double sign = view == RELDISP_CAMERA_LEFT ? -1.0 : 1.0;
  c.position = {sign * p.baseline / 2, kCameraHeight, 0.0};
  c.yaw = -sign * p.convergence * kDeg / 2;  // both turn toward the centre
  c.cos_yaw = std::cos(c.yaw);
  c.sin_yaw = std::sin(c.yaw);
  c.focal = (width / 2.0) / std::tan(p.hfov * kDeg / 2);
  c.cx = width / 2.0;
  c.cy = height / 2.0 + (view == RELDISP_CAMERA_RIGHT ? p.vertical_shift : 0);
  c.lens.k1 = p.distortion;
  c.lens.focal = c.focal;
  c.lens.cx = c.cx;
  c.lens.cy = c.cy;
  return c;
}

bool project(const Camera &c, const Vec3 &w, double &u, double &v) {
  const double dx = w.x - c.position.x, dy = w.y - c.position.y,
               dz = w.z - c.position.z;
  const double cs = std::cos(c.yaw), sn = std::sin(c.yaw);
  const double xc = dx * cs - dz * sn;
  const double zc = dx * sn + dz * cs;
  if (zc <= 1e-6) return false;
  u = c.cx + c.focal * xc / zc;
  v = c.cy - c.focal * dy / zc;
  return true;
}

Vec3 figure_point(const Figure &f, double s, double y) {
  return {f.x + s * std::cos(f.yaw), y, f.z + s * std::sin(f.yaw)};
}

double brightness_at(const ReldispSceneParams &p, double t) {
  if (p.flicker <= 0) return 1.0;
  // Auto-exposure steps every 0.8 s plus a slow beat of the mains flicker.
  const uint64_t step = static_cast<uint64_t>(std::floor(t / 0.8) + 1e6);
  const double jump = unit(splitmix(step ^ 0x5eedULL)) * 2 - 1;
  return 1.0 + p.flicker * (0.7 * jump + 0.3 * std::sin(2 * kPi * 3.0 * t));
}

std::vector<Vec3> outline_of(const Figure &f, bool shadow) {
  std::vector<std::array<double, 2>> outline;
  for (int k = 0; k < 48; k++) {
    const double a = 2 * kPi * k / 48;
    outline.push_back(
        {kHeadRadius * std::cos(a), kHeadY + kHeadRadius * std::sin(a)});
  }
  for (int side = 0; side < 2; side++) {
    double ax, ay, bx, by;
    arm_ends(f, side, ax, ay, bx, by);
    for (int k = 0; k < 48; k++) {
      const double a = 2 * kPi * k / 48;
      outline.push_back(
          {ax + kArmRadius * std::cos(a), ay + kArmRadius * std::sin(a)});
      outline.push_back(
          {bx + kArmRadius * std::cos(a), by + kArmRadius * std::sin(a)});
    }
  }
  // Straight edges are sampled along their length: a silhouette cut by
  // the frame edge has its extreme where the edge leaves the picture.
  auto edge = [&](double s0, double y0, double s1, double y1) {
    for (int k = 0; k <= 32; k++)
      outline.push_back({s0 + (s1 - s0) * k / 32, y0 + (y1 - y0) * k / 32});
  };
  for (double s : {-kTorsoHalfWidth, kTorsoHalfWidth}) edge(s, 0.85, s, 1.45);
  for (double s : {-0.14, 0.14}) edge(s, 0.0, s, 0.86);
  for (int side = 0; side < 2; side++) {
    double ax, ay, bx, by;
    arm_ends(f, side, ax, ay, bx, by);
    const double len = std::hypot(bx - ax, by - ay);
    const double nx = -(by - ay) / len * kArmRadius;
    const double ny = (bx - ax) / len * kArmRadius;
    edge(ax + nx, ay + ny, bx + nx, by + ny);
    edge(ax - nx, ay - ny, bx - nx, by - ny);
  }
  std::vector<Vec3> points;
  for (const auto &pt : outline)
    points.push_back(figure_point(f, pt[0], pt[1]));
  if (shadow) shadow_edge(f, [&](const Vec3 &w) { points.push_back(w); });
  return points;
}

}  // namespace reldisp::scene
