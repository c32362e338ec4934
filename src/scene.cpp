// SPDX-License-Identifier: LGPL-2.1-or-later
//
// The synthetic stereo scene: ray casting through two pinhole cameras onto
// planar figures and a wall, with procedural textures fixed at creation and
// edge pixels supersampled so that silhouettes sit at sub-pixel positions.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <exception>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "lens.hpp"
#include "reldisp-scene.h"
#include "scene-noise.hpp"
#include "scene-world.hpp"

using namespace reldisp::scene;

namespace {

using reldisp::scene_noise::splitmix;
using reldisp::scene_noise::unit;

// A tiling value-noise texture, generated once, sampled bilinearly.
class Texture {
 public:
  Texture(uint32_t seed, int size, double mean, double contrast, double stripes)
      : size_(size), texels_(static_cast<size_t>(size) * size) {
    if (size < 8 || (size & (size - 1)) != 0)
      throw std::invalid_argument("texture size must be a power of two");
    std::vector<double> acc(texels_.size(), 0.0);
    double amplitude = 1.0, total = 0.0;
    for (int cell = size / 4; cell >= 2; cell /= 2) {
      const int grid = size / cell;
      for (int y = 0; y < size; y++) {
        for (int x = 0; x < size; x++) {
          const double gx = static_cast<double>(x) / cell;
          const double gy = static_cast<double>(y) / cell;
          const int x0 = static_cast<int>(gx), y0 = static_cast<int>(gy);
          const double fx = gx - x0, fy = gy - y0;
          auto lattice = [&](int i, int j) {
            const uint64_t key = (static_cast<uint64_t>(seed) << 40) ^
                                 (static_cast<uint64_t>(cell) << 32) ^
                                 ((i % grid) * 65536u + (j % grid));
            return unit(splitmix(key)) * 2.0 - 1.0;
          };
          const double top =
              lattice(x0, y0) * (1 - fx) + lattice(x0 + 1, y0) * fx;
          const double bottom =
              lattice(x0, y0 + 1) * (1 - fx) + lattice(x0 + 1, y0 + 1) * fx;
          acc[static_cast<size_t>(y) * size + x] +=
              amplitude * (top * (1 - fy) + bottom * fy);
        }
      }
      total += amplitude;
      amplitude *= 0.6;
    }
    for (int y = 0; y < size; y++) {
      const double stripe =
          stripes > 0 ? std::sin(2 * kPi * y * stripes / size) : 0.0;
      for (int x = 0; x < size; x++) {
        const size_t i = static_cast<size_t>(y) * size + x;
        texels_[i] = static_cast<float>(
            mean + contrast * (acc[i] / total * 1.6 + 0.35 * stripe));
      }
    }
  }

  // u, v in texels; wraps around.
  double at(double u, double v) const {
    const double fu = std::floor(u), fv = std::floor(v);
    const double du = u - fu, dv = v - fv;
    const int x0 = wrap(static_cast<long>(fu)),
              y0 = wrap(static_cast<long>(fv));
    const int x1 = wrap(x0 + 1L), y1 = wrap(y0 + 1L);
    const double a = texel(x0, y0), b = texel(x1, y0);
    const double c = texel(x0, y1), d = texel(x1, y1);
    return (a * (1 - du) + b * du) * (1 - dv) + (c * (1 - du) + d * du) * dv;
  }

 private:
  // The sizes are powers of two: the mask is i modulo size, negative i too.
  int wrap(long i) const { return static_cast<int>(i & (size_ - 1)); }
  double texel(int x, int y) const {
    return texels_[static_cast<size_t>(y) * size_ + x];
  }
  int size_;
  std::vector<float> texels_;
};

// The surfaces: fixed, the same in every scene, so made once in a process
// (each source element and each test case makes its own scene).
struct Textures {
  Texture wall{11, 1024, 118, 45, 0};
  Texture cloth{23, 512, 150, 55, 18};
  Texture skin{37, 256, 178, 14, 0};
  Texture trousers{41, 256, 72, 20, 0};
};

const Textures &shared_textures() {
  static const Textures textures;
  return textures;
}

}  // namespace

struct _ReldispScene {
  ReldispSceneParams params;
  const Textures &textures = shared_textures();
  std::string last_error;
  std::vector<uint8_t> ids;
  std::vector<float> values;
  // The wall seen through each pixel centre, per view: the cameras do not
  // move, so it is cast once per size.
  struct WallCache {
    int width = 0, height = 0;
    std::vector<float> values;
  } walls[2];
};

namespace {

// Pixels [x0, x1) x [y0, y1) that a figure may cover: the image of the
// rectangle of its plane that holds every body part (with arms at any
// angle), one pixel wider each way for rounding.  The whole frame when part
// of that rectangle is behind the camera.
struct PixelBox {
  int x0, y0, x1, y1;
};

// The image box of world points: add() takes one in (false when it is
// behind the camera), pixels() gives the box a pixel wider each way for
// rounding.
struct ImageBounds {
  double u0 = 1e300, v0 = 1e300, u1 = -1e300, v1 = -1e300;
  bool add(const Camera &cam, const Vec3 &w) {
    double u, v;
    if (!project(cam, w, u, v)) return false;
    reldisp::distort_point(cam.lens, u, v);
    u0 = std::min(u0, u);
    u1 = std::max(u1, u);
    v0 = std::min(v0, v);
    v1 = std::max(v1, v);
    return true;
  }
  PixelBox pixels(int width, int height) const {
    auto clamp_to = [](double value, int limit) {
      return static_cast<int>(
          std::clamp(value, 0.0, static_cast<double>(limit)));
    };
    return {clamp_to(std::floor(u0) - 1, width),
            clamp_to(std::floor(v0) - 1, height),
            clamp_to(std::ceil(u1) + 1, width),
            clamp_to(std::ceil(v1) + 1, height)};
  }
};

// The pixels the tape may cover at any ripple.
PixelBox band_pixels(const Camera &cam, int width, int height) {
  ImageBounds b;
  constexpr double reach = kBandRipple + kBandHalfHeight;
  for (int k = 0; k <= 64; k++) {
    const double x = -kBandHalfLength + 2 * kBandHalfLength * k / 64;
    for (double y : {kBandY - reach, kBandY + reach})
      if (!b.add(cam, Vec3{x, y, kBandDepth})) return {0, 0, width, height};
  }
  return b.pixels(width, height);
}

PixelBox figure_pixels(const Camera &cam, const Figure &f, bool shadow,
                       int width, int height) {
  // The rectangle's outline, sampled along its edges: a distorting lens
  // bends them, and the image of the outline bounds the image of the inside.
  const int samples = cam.lens.distorts() ? 16 : 1;
  ImageBounds b;
  bool in_front = true;
  for (int k = 0; k <= samples; k++) {
    const double t = static_cast<double>(k) / samples;
    const double s_along = -kFigureReach + 2 * kFigureReach * t,
                 y_along = kFigureTop * t;
    const double points[4][2] = {{s_along, 0.0},
                                 {s_along, kFigureTop},
                                 {-kFigureReach, y_along},
                                 {kFigureReach, y_along}};
    for (const auto &pt : points)
      in_front &= b.add(cam, figure_point(f, pt[0], pt[1]));
  }
  if (shadow) shadow_edge(f, [&](const Vec3 &w) { in_front &= b.add(cam, w); });
  if (!in_front) return {0, 0, width, height};
  return b.pixels(width, height);
}

struct Sample {
  int id;
  double value;
};

// Where a ray from o along dir meets a figure's plane: the distance along
// the ray and the position s across the figure.  Not valid where it misses
// the plane, meets it behind the camera, or passes wider than any body part
// reaches: none of those can be hit.
struct PlaneHit {
  double k, s;
  bool valid;
};

PlaneHit plane_hit(const FigureGeometry &g, const Vec3 &o, const Vec3 &dir) {
  const Figure &f = g.figure;
  const Vec3 normal{-g.sin_yaw, 0.0, g.cos_yaw};
  const double denom = normal.x * dir.x + normal.z * dir.z;
  if (std::fabs(denom) < 1e-9) return {0.0, 0.0, false};
  const double k = (normal.x * (f.x - o.x) + normal.z * (f.z - o.z)) / denom;
  if (k <= 0) return {k, 0.0, false};
  const Vec3 p{o.x + k * dir.x, 0.0, o.z + k * dir.z};
  const double s = (p.x - f.x) * g.cos_yaw + (p.z - f.z) * g.sin_yaw;
  return {k, s, std::fabs(s) <= kFigureReach + kBoundsSlack};
}

// Where a ray meets the tape's plane, within the tape's length.
struct BandHit {
  double k, centre;
  bool valid, white;
};

BandHit band_hit(const Scenery &scenery, const Vec3 &o, const Vec3 &dir) {
  if (!scenery.band || !(dir.z > 1e-9)) return {0.0, 0.0, false, false};
  const double k = (kBandDepth - o.z) / dir.z;
  const double x = o.x + k * dir.x;
  if (!(std::fabs(x) <= kBandHalfLength)) return {k, 0.0, false, false};
  // Red and white stripes, 20 cm each.
  const bool white = static_cast<long>(std::floor(x / 0.2)) & 1;
  return {k, band_centre(x, scenery.t), true, white};
}

// What a ray shows, given where it meets each candidate figure's plane
// (hits, indexed by figure) and the tape's.  Only the figures whose bit is
// set in candidates can be hit; bit n stands for the tape.  The wall value,
// when known, is passed as wall (NaN: cast it).
Sample shade(const _ReldispScene &scene, const Scenery &scenery, const Vec3 &o,
             const Vec3 &dir, const FigureGeometry *figures, int n,
             const PlaneHit *hits, const BandHit &band, unsigned candidates,
             double wall) {
  double nearest = std::numeric_limits<double>::infinity();
  Sample hit{0, 0.0};
  for (int i = 0; i < n; i++) {
    if (!(candidates >> i & 1u)) continue;
    const PlaneHit &h = hits[i];
    if (!h.valid || h.k >= nearest) continue;
    const double y = o.y + h.k * dir.y;
    const int part = body_part(figures[i], h.s, y);
    if (!part) continue;
    nearest = h.k;
    const double tu = (h.s + 1.0) * 256, tv = y * 256;
    double value;
    switch (part) {
      case 1:
        value = scene.textures.trousers.at(tu, tv);
        break;
      case 3:
        value = scene.textures.skin.at(tu, tv);
        break;
      default:
        value = scene.textures.cloth.at(tu + 97 * i, tv);
        break;
    }
    hit = {1 + i, value};
  }
  if (band.valid && (candidates >> n & 1u) && band.k < nearest) {
    const double y = o.y + band.k * dir.y;
    if (std::fabs(y - band.centre) <= kBandHalfHeight) {
      nearest = band.k;
      hit = {1 + n, band.white ? 215.0 : 95.0};
    }
  }
  if (hit.id != 0) return hit;
  // The floor, seen below the horizon short of the wall.
  const double k_floor = dir.y < -1e-9 ? -o.y / dir.y : -1.0;
  const bool on_floor = scenery.floor && k_floor > 0 &&
                        o.z + k_floor * dir.z < scenery.wall_depth;
  const double fx = o.x + k_floor * dir.x, fz = o.z + k_floor * dir.z;
  if (!std::isnan(wall)) {
    hit.value = wall;
  } else if (on_floor) {
    hit.value = scene.textures.wall.at((fx + 4.0) * 160 + 517, fz * 160);
  } else {
    const double k = (scenery.wall_depth - o.z) / dir.z;
    const double wx = o.x + k * dir.x, wy = o.y + k * dir.y;
    hit.value = scene.textures.wall.at((wx + 4.0) * 128, (wy + 1.0) * 128);
  }
  if (on_floor) {
    for (int i = 0; i < n; i++) {
      if (!(candidates >> i & 1u)) continue;
      const Figure &f = figures[i].figure;
      const double dx = (fx - f.x - kShadowOffsetX) / kShadowRadiusX;
      const double dz = (fz - f.z - kShadowOffsetZ) / kShadowRadiusZ;
      // Either alone at 1 or more puts the point outside: no square root.
      if (std::fabs(dx) >= 1.0 || std::fabs(dz) >= 1.0) continue;
      const double r = std::sqrt(dx * dx + dz * dz);
      if (r >= 1.0) continue;
      const double darkness = std::min(1.0, (1.0 - r) / kShadowRim);
      hit.value *= 1.0 - kShadowDepth * darkness;
    }
  }
  return hit;
}

// The ray through the ideal image point that the lens shows at (u, v), in
// world coordinates.
Vec3 ray_direction(const Camera &cam, double u, double v) {
  reldisp::undistort_point(cam.lens, u, v);
  const double xc = (u - cam.cx) / cam.focal, yc = -(v - cam.cy) / cam.focal;
  const double cs = cam.cos_yaw, sn = cam.sin_yaw;
  return {xc * cs + sn, yc, -xc * sn + cs};
}

// What the camera shows at (u, v).
Sample cast(const _ReldispScene &scene, const Scenery &scenery,
            const Camera &cam, const FigureGeometry *figures, int n, double u,
            double v, unsigned candidates = ~0u,
            double wall = std::numeric_limits<double>::quiet_NaN()) {
  const Vec3 dir = ray_direction(cam, u, v);
  PlaneHit hits[RELDISP_SCENE_MAX_FIGURES];
  for (int i = 0; i < n; i++)
    if (candidates >> i & 1u)
      hits[i] = plane_hit(figures[i], cam.position, dir);
  const BandHit band = (candidates >> n & 1u)
                           ? band_hit(scenery, cam.position, dir)
                           : BandHit{0.0, 0.0, false, false};
  return shade(scene, scenery, cam.position, dir, figures, n, hits, band,
               candidates, wall);
}

// A soft lens: values (width x height) blurred by a Gaussian of sigma px,
// the picture's edge repeated beyond it.
void blur_values(std::vector<float> &values, int width, int height,
                 double sigma) {
  const int radius = static_cast<int>(std::ceil(3 * sigma));
  std::vector<float> weights(2 * radius + 1);
  double total = 0.0;
  for (int k = -radius; k <= radius; k++)
    total += weights[k + radius] =
        static_cast<float>(std::exp(-k * k / (2 * sigma * sigma)));
  for (float &w : weights) w = static_cast<float>(w / total);
  std::vector<float> pass(values.size());
  for (int y = 0; y < height; y++)
    for (int x = 0; x < width; x++) {
      float sum = 0.0f;
      for (int k = -radius; k <= radius; k++)
        sum += weights[k + radius] * values[static_cast<size_t>(y) * width +
                                            std::clamp(x + k, 0, width - 1)];
      pass[static_cast<size_t>(y) * width + x] = sum;
    }
  for (int y = 0; y < height; y++)
    for (int x = 0; x < width; x++) {
      float sum = 0.0f;
      for (int k = -radius; k <= radius; k++)
        sum +=
            weights[k + radius] *
            pass[static_cast<size_t>(std::clamp(y + k, 0, height - 1)) * width +
                 x];
      values[static_cast<size_t>(y) * width + x] = sum;
    }
}

const char *check_params(const ReldispSceneParams &p) {
  // Read as an int: a C caller may store any value in the enum field.
  int scenario;
  std::memcpy(&scenario, &p.scenario, sizeof(scenario));
  if (scenario < RELDISP_SCENARIO_WALK || scenario > RELDISP_SCENARIO_CROWD)
    return "unknown scenario";
  if (!(p.baseline > 0 && p.baseline <= 10))
    return "baseline must be in (0, 10] m";
  if (!(p.hfov > 0 && p.hfov <= 170)) return "hfov must be in (0, 170] degrees";
  if (!(std::fabs(p.convergence) <= 30))
    return "convergence must be within 30 degrees";
  if (!(std::fabs(p.vertical_shift) <= 1000))
    return "vertical_shift must be within 1000 px";
  if (!(p.distance >= 0.3 && p.distance <= 5.5))
    return "distance must be in [0.3, 5.5] m";
  if (!(p.noise >= 0 && p.noise <= 100)) return "noise must be in [0, 100]";
  if (!(p.flicker >= 0 && p.flicker <= 1)) return "flicker must be in [0, 1]";
  if (!(p.gain >= 0.1 && p.gain <= 4)) return "gain must be in [0.1, 4]";
  if (!(p.blur >= 0 && p.blur <= 10)) return "blur must be in [0, 10] px";
  if (!(std::fabs(p.distortion) <= 0.5)) return "distortion must be within 0.5";
  return nullptr;
}

}  // namespace

extern "C" {

void reldisp_scene_params_init_defaults(ReldispSceneParams *params) {
  if (!params) return;
  params->scenario = RELDISP_SCENARIO_WALK;
  params->baseline = 0.08;
  params->hfov = 60.0;
  params->convergence = 0.0;
  params->vertical_shift = 0.0;
  params->distance = 1.0;
  params->noise = 0.0;
  params->flicker = 0.0;
  params->gain = 1.0;
  params->blur = 0.0;
  params->distortion = 0.0;
}

ReldispScene *reldisp_scene_new(const ReldispSceneParams *params,
                                const char **error_message) {
  ReldispSceneParams p;
  reldisp_scene_params_init_defaults(&p);
  if (params) p = *params;
  if (const char *why = check_params(p)) {
    if (error_message) *error_message = why;
    return nullptr;
  }
  try {
    ReldispScene *scene = new ReldispScene;
    scene->params = p;
    if (error_message) *error_message = "";
    return scene;
  } catch (const std::exception &) {
    if (error_message) *error_message = "out of memory";
    return nullptr;
  }
}

void reldisp_scene_free(ReldispScene *scene) { delete scene; }

const char *reldisp_scene_last_error(const ReldispScene *scene) {
  return scene ? scene->last_error.c_str() : "scene is NULL";
}

double reldisp_scene_focal_length(const ReldispScene *scene, int width) {
  if (!scene) return 0.0;
  return (width / 2.0) / std::tan(scene->params.hfov * kDeg / 2);
}

ReldispStatus reldisp_scene_render(ReldispScene *scene, ReldispCamera view,
                                   double t, int width, int height,
                                   uint8_t *luma, int luma_stride,
                                   uint8_t *surface, int surface_stride) {
  if (!scene) return RELDISP_ERROR_INVALID_ARGUMENT;
  if (!luma || width < 1 || height < 1 || width > RELDISP_MAX_FRAME_SIDE ||
      height > RELDISP_MAX_FRAME_SIDE || luma_stride < width ||
      (surface && surface_stride < width) ||
      (view != RELDISP_CAMERA_LEFT && view != RELDISP_CAMERA_RIGHT) ||
      !std::isfinite(t)) {
    scene->last_error = "invalid render arguments";
    return RELDISP_ERROR_INVALID_ARGUMENT;
  }
  try {
    const ReldispSceneParams &p = scene->params;
    Figure placed[RELDISP_SCENE_MAX_FIGURES];
    FigureGeometry figures[RELDISP_SCENE_MAX_FIGURES];
    const int n = figures_at(p, t, placed);
    for (int i = 0; i < n; i++) figures[i] = geometry_of(placed[i]);
    const Scenery scenery = scenery_at(p, t);
    const Camera cam = camera_for(p, view, width, height);
    const size_t pixels = static_cast<size_t>(width) * height;
    scene->ids.resize(pixels);
    scene->values.resize(pixels);

    _ReldispScene::WallCache &wall = scene->walls[view];
    if (wall.width != width || wall.height != height) {
      wall.values.resize(pixels);
      for (int y = 0; y < height; y++)
        for (int x = 0; x < width; x++)
          wall.values[static_cast<size_t>(y) * width + x] = static_cast<float>(
              cast(*scene, scenery, cam, figures, 0, x + 0.5, y + 0.5, 0u)
                  .value);
      wall.width = width;
      wall.height = height;
    }
    PixelBox boxes[RELDISP_SCENE_MAX_FIGURES + 1];
    for (int i = 0; i < n; i++)
      boxes[i] = figure_pixels(cam, placed[i], scenery.floor, width, height);
    const int n_boxes = n + (scenery.band ? 1 : 0);
    if (scenery.band) boxes[n] = band_pixels(cam, width, height);
    // The figures (and the tape) a pixel may show, a bit each; casting only
    // those gives the same samples as casting all of them.
    auto candidates_at = [&](int x, int y) {
      unsigned bits = 0;
      for (int i = 0; i < n_boxes; i++)
        if (x >= boxes[i].x0 && x < boxes[i].x1 && y >= boxes[i].y0 &&
            y < boxes[i].y1)
          bits |= 1u << i;
      return bits;
    };
    // Without a distorting lens a ray's direction across depends on its
    // column alone and its direction up on its row alone: where the rays
    // meet each figure's plane and the tape's is found once per column.
    const bool pinhole = !cam.lens.distorts();
    std::vector<Vec3> column_rays, row_rays;
    std::vector<PlaneHit> column_hits;
    std::vector<BandHit> column_bands;
    if (pinhole) {
      column_rays.resize(width);
      row_rays.resize(height);
      column_hits.resize(static_cast<size_t>(width) * std::max(n, 1));
      column_bands.resize(width);
      for (int x = 0; x < width; x++) {
        const Vec3 dir = column_rays[x] = ray_direction(cam, x + 0.5, 0.5);
        for (int k = 0; k < n; k++)
          column_hits[static_cast<size_t>(x) * n + k] =
              plane_hit(figures[k], cam.position, dir);
        column_bands[x] = band_hit(scenery, cam.position, dir);
      }
      for (int y = 0; y < height; y++)
        row_rays[y] = ray_direction(cam, 0.5, y + 0.5);
    }
    for (int y = 0; y < height; y++) {
      for (int x = 0; x < width; x++) {
        const size_t i = static_cast<size_t>(y) * width + x;
        const unsigned candidates = candidates_at(x, y);
        if (!candidates) {
          scene->ids[i] = 0;
          scene->values[i] = wall.values[i];
          continue;
        }
        const Sample s =
            pinhole
                ? shade(*scene, scenery, cam.position,
                        Vec3{column_rays[x].x, row_rays[y].y, column_rays[x].z},
                        figures, n,
                        column_hits.data() + static_cast<size_t>(x) * n,
                        column_bands[x], candidates, wall.values[i])
                : cast(*scene, scenery, cam, figures, n, x + 0.5, y + 0.5,
                       candidates, wall.values[i]);
        scene->ids[i] = static_cast<uint8_t>(s.id);
        scene->values[i] = static_cast<float>(s.value);
      }
    }
    // Supersample where the surface changes: silhouettes land at sub-pixel
    // positions (steps of 1/4 px across, 1/2 px down).
    static const double kOffsetsX[4] = {0.125, 0.375, 0.625, 0.875};
    static const double kOffsetsY[2] = {0.25, 0.75};
    for (int y = 0; y < height; y++) {
      for (int x = 0; x < width; x++) {
        const size_t i = static_cast<size_t>(y) * width + x;
        const uint8_t id = scene->ids[i];
        const bool edge = (x + 1 < width && scene->ids[i + 1] != id) ||
                          (x > 0 && scene->ids[i - 1] != id) ||
                          (y + 1 < height && scene->ids[i + width] != id) ||
                          (y > 0 && scene->ids[i - width] != id);
        if (!edge) continue;
        const unsigned candidates = candidates_at(x, y);
        double sum = 0.0;
        for (double oy : kOffsetsY)
          for (double ox : kOffsetsX)
            sum += cast(*scene, scenery, cam, figures, n, x + ox, y + oy,
                        candidates)
                       .value;
        scene->values[i] = static_cast<float>(sum / 8.0);
      }
    }

    if (p.blur > 0) blur_values(scene->values, width, height, p.blur);
    const double gain = brightness_at(p, t) * p.gain;
    const uint64_t frame_key =
        splitmix(static_cast<uint64_t>(std::llround(t * 1e6)) * 2 +
                 static_cast<uint64_t>(view));
    for (int y = 0; y < height; y++) {
      uint8_t *row = luma + static_cast<ptrdiff_t>(y) * luma_stride;
      const size_t first = static_cast<size_t>(y) * width;
      if (p.noise > 0)
        reldisp::scene_noise::noisy_row(scene->values.data() + first, gain,
                                        p.noise, frame_key, first, width, row);
      else
        for (int x = 0; x < width; x++)
          row[x] =
              reldisp::scene_noise::grey_level(scene->values[first + x] * gain);
      if (surface)
        std::memcpy(surface + static_cast<ptrdiff_t>(y) * surface_stride,
                    scene->ids.data() + static_cast<size_t>(y) * width, width);
    }
    scene->last_error.clear();
    return RELDISP_OK;
  } catch (const std::bad_alloc &) {
    scene->last_error = "out of memory";
    return RELDISP_ERROR_NO_MEMORY;
  } catch (const std::exception &e) {
    scene->last_error = e.what();
    return RELDISP_ERROR_INTERNAL;
  }
}

ReldispStatus reldisp_scene_truth(ReldispScene *scene, double t, int width,
                                  int height, ReldispSceneTruth *truth) {
  if (!scene || !truth || width < 1 || height < 1 || !std::isfinite(t))
    return RELDISP_ERROR_INVALID_ARGUMENT;
  std::memset(truth, 0, sizeof(*truth));
  const ReldispSceneParams &p = scene->params;
  Figure figures[RELDISP_SCENE_MAX_FIGURES];
  const int n = figures_at(p, t, figures);
  const Camera left = camera_for(p, RELDISP_CAMERA_LEFT, width, height);
  const Camera right = camera_for(p, RELDISP_CAMERA_RIGHT, width, height);
  truth->n_figures = n;
  truth->brightness = brightness_at(p, t);

  const Scenery scenery = scenery_at(p, t);
  if (scenery.band) {
    double ul = 0, vl = 0, ur = 0, vr = 0;
    project(left, Vec3{0.0, kBandY, kBandDepth}, ul, vl);
    project(right, Vec3{0.0, kBandY, kBandDepth}, ur, vr);
    truth->band_disparity = ul - ur;
  }
  // Each figure's extent in each view (ignoring the frame), to tell which
  // are occluded: {u0, u1, v0, v1} per view.
  double extent[RELDISP_SCENE_MAX_FIGURES][2][4];
  for (int i = 0; i < n; i++) {
    const Figure &f = figures[i];
    const std::vector<Vec3> outline = outline_of(f, scenery.floor);
    ReldispFigureTruth &ft = truth->figures[i];
    ft.id = i + 1;
    ft.within_both_views = 1;
    double best_min = std::numeric_limits<double>::infinity();
    double best_max = -best_min;
    for (int c = 0; c < 2; c++) {
      extent[i][c][0] = extent[i][c][2] = best_min;
      extent[i][c][1] = extent[i][c][3] = best_max;
    }
    for (const Vec3 &w : outline) {
      double ul, vl, ur, vr;
      if (!project(left, w, ul, vl) || !project(right, w, ur, vr)) {
        ft.within_both_views = 0;
        continue;
      }
      // Only what the left camera's picture shows counts, and which point is
      // extreme there: through its lens.
      double seen[2][2] = {{ul, vl}, {ur, vr}};
      reldisp::distort_point(left.lens, seen[0][0], seen[0][1]);
      reldisp::distort_point(right.lens, seen[1][0], seen[1][1]);
      for (int c = 0; c < 2; c++) {
        const double u = seen[c][0], v = seen[c][1];
        if ((u < 0 || u > width) && v >= 0 && v <= height)
          ft.within_both_views = 0;
        extent[i][c][0] = std::min(extent[i][c][0], u);
        extent[i][c][1] = std::max(extent[i][c][1], u);
        extent[i][c][2] = std::min(extent[i][c][2], v);
        extent[i][c][3] = std::max(extent[i][c][3], v);
      }
      const double seen_u = seen[0][0], seen_v = seen[0][1];
      if (seen_v < 0 || seen_v > height || seen_u < 0 || seen_u > width)
        continue;
      if (seen_u < best_min) {
        best_min = seen_u;
        ft.leftmost_x[0] = ul;
        ft.leftmost_x[1] = ur;
        ft.leftmost_disparity = ul - ur;
        ft.leftmost_depth = w.z;
      }
      if (seen_u > best_max) {
        best_max = seen_u;
        ft.rightmost_x[0] = ul;
        ft.rightmost_x[1] = ur;
        ft.rightmost_disparity = ul - ur;
        ft.rightmost_depth = w.z;
      }
    }
    double ul = 0, vl = 0, ur = 0, vr = 0;
    const Vec3 centre{f.x, 1.2, f.z};
    project(left, centre, ul, vl);
    project(right, centre, ur, vr);
    ft.depth = f.z;
    ft.disparity = ul - ur;
  }
  // Occluded: a nearer figure's extent overlaps this one's in either view
  // (within a pixel).
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      if (j == i || figures[j].z >= figures[i].z) continue;
      for (int c = 0; c < 2; c++) {
        const double *a = extent[i][c], *b = extent[j][c];
        if (a[0] < b[1] + 1 && b[0] < a[1] + 1 && a[2] < b[3] + 1 &&
            b[2] < a[3] + 1)
          truth->figures[i].occluded = 1;
      }
    }
  return RELDISP_OK;
}

}  // extern "C"
