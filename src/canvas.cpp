// SPDX-License-Identifier: LGPL-2.1-or-later
//
// Annotation drawing over OpenCV's imgproc primitives, plane by plane: each
// plane is wrapped (no copy) as a Mat with as many channels as bytes per
// sample, and every primitive is drawn once per plane with the plane's
// subsampling and the colour's value for each byte.  Text is blended from
// glyphs drawn once per size.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <exception>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "reldisp-canvas.h"

namespace {

constexpr int kSubPixelBits = 4;  // cv::line's fixed-point shift
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

struct Yuv {
  int y, u, v;
};

Yuv to_yuv(uint32_t rgb) {
  const int r = (rgb >> 16) & 0xff, g = (rgb >> 8) & 0xff, b = rgb & 0xff;
  // BT.601, limited range.
  const int y = 16 + ((66 * r + 129 * g + 25 * b + 128) >> 8);
  const int u = 128 + ((-38 * r - 74 * g + 112 * b + 128) >> 8);
  const int v = 128 + ((112 * r - 94 * g - 18 * b + 128) >> 8);
  return {std::clamp(y, 0, 255), std::clamp(u, 0, 255), std::clamp(v, 0, 255)};
}

int channel_value(ReldispChannel channel, uint32_t rgb, const Yuv &yuv) {
  switch (channel) {
    case RELDISP_CHANNEL_Y:
      return yuv.y;
    case RELDISP_CHANNEL_U:
      return yuv.u;
    case RELDISP_CHANNEL_V:
      return yuv.v;
    case RELDISP_CHANNEL_R:
      return (rgb >> 16) & 0xff;
    case RELDISP_CHANNEL_G:
      return (rgb >> 8) & 0xff;
    case RELDISP_CHANNEL_B:
      return rgb & 0xff;
    case RELDISP_CHANNEL_A:
    case RELDISP_CHANNEL_NONE:
      return 255;
  }
  return 255;
}

cv::Mat wrap(const ReldispCanvas &canvas, const ReldispCanvasPlane &plane) {
  const int cols = -((-canvas.width) >> plane.shift_x);
  const int rows = -((-canvas.height) >> plane.shift_y);
  return cv::Mat(rows, cols, CV_8UC(plane.sample_size), plane.data,
                 static_cast<size_t>(plane.stride));
}

cv::Scalar colour_for(const ReldispCanvasPlane &plane, uint32_t rgb) {
  const Yuv yuv = to_yuv(rgb);
  cv::Scalar s;
  for (int i = 0; i < plane.sample_size; i++)
    s[i] = channel_value(plane.channels[i], rgb, yuv);
  return s;
}

cv::Point fixed_point(double x, double y, const ReldispCanvasPlane &plane) {
  const double scale = 1 << kSubPixelBits;
  return {static_cast<int>(std::lround(x * scale / (1 << plane.shift_x))),
          static_cast<int>(std::lround(y * scale / (1 << plane.shift_y)))};
}

int plane_thickness(int thickness, const ReldispCanvasPlane &plane) {
  return std::max(1, thickness >> std::max(plane.shift_x, plane.shift_y));
}

template <typename Draw>
void for_each_plane(const ReldispCanvas *canvas, Draw &&draw) {
  if (!canvas || reldisp_canvas_validate(canvas, nullptr) != RELDISP_OK) return;
  // Drawing never throws for a validated canvas; this keeps a surprise from
  // crossing into C.
  try {
    for (int p = 0; p < canvas->n_planes; p++) {
      const ReldispCanvasPlane &plane = canvas->planes[p];
      cv::Mat mat = wrap(*canvas, plane);
      draw(mat, plane);
    }
  } catch (const std::exception &) {
  }
}

// Text is drawn from glyphs rendered once per font size and thread: the
// anti-aliased strokes of a label, drawn afresh on every plane of every
// frame, cost more than the rest of the annotation and the analysis of a
// frame together.
struct GlyphFont {
  static constexpr int kFirst = 32, kLast = 126;
  struct Glyph {
    bool ready = false;
    int advance = 0;             // px to the next glyph's origin
    std::vector<uint8_t> alpha;  // coverage, box_width x box_height
    int box_width = 0;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // where the coverage is not 0
  };
  double scale = 0.0;
  int thickness = 0;
  int margin = 0;       // around each glyph for its strokes' width
  int text_height = 0;  // as cv::getTextSize gives them
  int baseline = 0;
  int box_height = 0;
  std::array<Glyph, kLast - kFirst + 1> glyphs;

  GlyphFont(double s, int t) : scale(s), thickness(t) {
    margin = thickness + 2;
    text_height =
        cv::getTextSize("A", kFont, scale, thickness, &baseline).height;
    box_height = text_height + baseline + 2 * margin;
  }

  static int index(char c) {
    const int u = static_cast<unsigned char>(c);
    return (u < kFirst || u > kLast ? '?' : u) - kFirst;
  }

  const Glyph &glyph(char c) {
    Glyph &g = glyphs[index(c)];
    if (g.ready) return g;
    const std::string one(1, static_cast<char>(index(c) + kFirst));
    g.advance = cv::getTextSize(one, kFont, scale, thickness, nullptr).width -
                thickness;
    g.box_width = std::max(1, g.advance) + 2 * margin;
    g.alpha.assign(static_cast<size_t>(g.box_width) * box_height, 0);
    cv::Mat mask(box_height, g.box_width, CV_8UC1, g.alpha.data());
    cv::putText(mask, one, cv::Point(margin, margin + text_height), kFont,
                scale, cv::Scalar(255), thickness, cv::LINE_AA);
    const cv::Rect covered = cv::boundingRect(mask);
    g.x0 = covered.x;
    g.y0 = covered.y;
    g.x1 = covered.x + covered.width;
    g.y1 = covered.y + covered.height;
    g.ready = true;
    return g;
  }

  int width(const char *text) {
    int w = 0;
    for (const char *c = text; *c; c++) w += glyph(*c).advance;
    return w + thickness;
  }
};

GlyphFont &font_for(double scale, int thickness) {
  // A few sizes per thread: one per output size in practice.
  thread_local std::vector<std::unique_ptr<GlyphFont>> fonts;
  for (auto &f : fonts)
    if (f->scale == scale && f->thickness == thickness) return *f;
  if (fonts.size() >= 4) fonts.erase(fonts.begin());
  fonts.push_back(std::make_unique<GlyphFont>(scale, thickness));
  return *fonts.back();
}

// Blends a glyph's coverage into a plane in the given colour, the glyph's
// box at frame coordinates (x, y); a subsampled plane takes the coverage at
// the frame pixels it samples.
void blend_glyph(cv::Mat &mat, const ReldispCanvasPlane &plane,
                 const GlyphFont::Glyph &g, int x, int y,
                 const cv::Scalar &colour) {
  const int sx = plane.shift_x, sy = plane.shift_y, n = plane.sample_size;
  int c[4];
  for (int i = 0; i < n; i++) c[i] = static_cast<int>(colour[i]);
  // The first covered glyph pixel on a sampled frame row (column).
  auto first_sampled = [](int from, int origin, int shift) {
    int f = std::max(from, -origin);
    const int step = 1 << shift;
    return f + ((step - ((origin + f) & (step - 1))) & (step - 1));
  };
  const int gy0 = first_sampled(g.y0, y, sy);
  const int gx0 = first_sampled(g.x0, x, sx);
  const int gy1 = std::min(g.y1, (mat.rows << sy) - y);
  const int gx1 = std::min(g.x1, (mat.cols << sx) - x);
  for (int gy = gy0; gy < gy1; gy += 1 << sy) {
    const uint8_t *a = g.alpha.data() + static_cast<size_t>(gy) * g.box_width;
    uint8_t *row = mat.ptr<uint8_t>((y + gy) >> sy);
    for (int gx = gx0; gx < gx1; gx += 1 << sx) {
      const int coverage = a[gx];
      if (!coverage) continue;
      uint8_t *sample = row + static_cast<ptrdiff_t>((x + gx) >> sx) * n;
      for (int i = 0; i < n; i++) {
        const int change = (c[i] - sample[i]) * coverage;
        sample[i] = static_cast<uint8_t>(
            sample[i] + (change + (change >= 0 ? 127 : -127)) / 255);
      }
    }
  }
}

}  // namespace

extern "C" {

ReldispStatus reldisp_canvas_validate(const ReldispCanvas *canvas,
                                      const char **message) {
  const char *why = nullptr;
  if (!canvas) {
    why = "canvas is NULL";
  } else if (canvas->width < 1 || canvas->height < 1 ||
             canvas->width > RELDISP_MAX_FRAME_SIDE * 2 ||
             canvas->height > RELDISP_MAX_FRAME_SIDE) {
    why = "canvas size is out of range";
  } else if (canvas->n_planes < 1 ||
             canvas->n_planes > RELDISP_CANVAS_MAX_PLANES) {
    why = "canvas must have 1 to 4 planes";
  } else {
    for (int p = 0; p < canvas->n_planes && !why; p++) {
      const ReldispCanvasPlane &plane = canvas->planes[p];
      if (!plane.data)
        why = "canvas plane data is NULL";
      else if (plane.sample_size < 1 || plane.sample_size > 4)
        why = "canvas sample size must be 1 to 4 bytes";
      else if (plane.shift_x < 0 || plane.shift_x > 2 || plane.shift_y < 0 ||
               plane.shift_y > 2)
        why = "canvas subsampling shift must be 0 to 2";
      else if (plane.stride <
               (-((-canvas->width) >> plane.shift_x)) * plane.sample_size)
        why = "canvas plane stride is too small";
    }
  }
  if (message) *message = why ? why : "";
  return why ? RELDISP_ERROR_INVALID_ARGUMENT : RELDISP_OK;
}

void reldisp_canvas_line(const ReldispCanvas *canvas, double x0, double y0,
                         double x1, double y1, uint32_t rgb, int thickness) {
  for_each_plane(canvas, [&](cv::Mat &mat, const ReldispCanvasPlane &plane) {
    cv::line(mat, fixed_point(x0, y0, plane), fixed_point(x1, y1, plane),
             colour_for(plane, rgb), plane_thickness(thickness, plane),
             cv::LINE_8, kSubPixelBits);
  });
}

void reldisp_canvas_rectangle(const ReldispCanvas *canvas, double x0, double y0,
                              double x1, double y1, uint32_t rgb,
                              int thickness) {
  for_each_plane(canvas, [&](cv::Mat &mat, const ReldispCanvasPlane &plane) {
    cv::rectangle(mat, fixed_point(x0, y0, plane), fixed_point(x1, y1, plane),
                  colour_for(plane, rgb), plane_thickness(thickness, plane),
                  cv::LINE_8, kSubPixelBits);
  });
}

void reldisp_canvas_fill(const ReldispCanvas *canvas, int x, int y, int width,
                         int height, uint32_t rgb) {
  if (width <= 0 || height <= 0) return;
  for_each_plane(canvas, [&](cv::Mat &mat, const ReldispCanvasPlane &plane) {
    const int px0 = x >> plane.shift_x, py0 = y >> plane.shift_y;
    const int px1 = -((-(x + width)) >> plane.shift_x);
    const int py1 = -((-(y + height)) >> plane.shift_y);
    const cv::Rect area = cv::Rect(px0, py0, px1 - px0, py1 - py0) &
                          cv::Rect(0, 0, mat.cols, mat.rows);
    if (area.area() > 0) mat(area).setTo(colour_for(plane, rgb));
  });
}

void reldisp_canvas_label(const ReldispCanvas *canvas, int x, int y,
                          const char *text, double scale, uint32_t rgb,
                          uint32_t backing_rgb) {
  if (!canvas || !text || !*text || !(scale > 0.0)) return;
  if (reldisp_canvas_validate(canvas, nullptr) != RELDISP_OK) return;
  const int thickness = std::max(1, static_cast<int>(std::lround(scale * 2)));
  try {
    GlyphFont &font = font_for(scale, thickness);
    const int pad = std::max(2, static_cast<int>(std::lround(scale * 4)));
    reldisp_canvas_fill(canvas, x, y, font.width(text) + 2 * pad,
                        font.text_height + font.baseline + 2 * pad,
                        backing_rgb);
    for_each_plane(canvas, [&](cv::Mat &mat, const ReldispCanvasPlane &plane) {
      const cv::Scalar colour = colour_for(plane, rgb);
      int pen = x + pad;
      for (const char *c = text; *c; c++) {
        const GlyphFont::Glyph &g = font.glyph(*c);
        blend_glyph(mat, plane, g, pen - font.margin, y + pad - font.margin,
                    colour);
        pen += g.advance;
      }
    });
  } catch (const std::exception &) {
    // Out of memory for a glyph: the label is left out, nothing else.
  }
}

void reldisp_canvas_put_grey(const ReldispCanvas *canvas, int x, int y,
                             const uint8_t *grey, int grey_stride, int width,
                             int height) {
  if (!grey || width <= 0 || height <= 0 || grey_stride < width) return;
  for_each_plane(canvas, [&](cv::Mat &mat, const ReldispCanvasPlane &plane) {
    const int sx = plane.shift_x, sy = plane.shift_y;
    const int n = plane.sample_size;
    for (int py = std::max(0, y >> sy); py < mat.rows; py++) {
      const int fy = py << sy;
      if (fy - y >= height) break;
      if (fy < y) continue;
      uint8_t *row = mat.ptr<uint8_t>(py);
      const uint8_t *src = grey + static_cast<ptrdiff_t>(fy - y) * grey_stride;
      for (int px = std::max(0, x >> sx); px < mat.cols; px++) {
        const int fx = px << sx;
        if (fx - x >= width) break;
        if (fx < x) continue;
        const uint8_t g = src[fx - x];
        for (int i = 0; i < n; i++) {
          const ReldispChannel c = plane.channels[i];
          uint8_t v = 255;
          if (c == RELDISP_CHANNEL_Y || c == RELDISP_CHANNEL_R ||
              c == RELDISP_CHANNEL_G || c == RELDISP_CHANNEL_B)
            v = g;
          else if (c == RELDISP_CHANNEL_U || c == RELDISP_CHANNEL_V)
            v = 128;
          row[px * n + i] = v;
        }
      }
    }
  });
}

}  // extern "C"
