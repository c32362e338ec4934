/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * Drawing annotations straight into a video frame of any 8-bit planar,
 * semi-planar or packed layout, described plane by plane so that the caller
 * (which knows the pixel format) needs no conversion.  No GStreamer types.
 */

#ifndef RELDISP_CANVAS_H
#define RELDISP_CANVAS_H

#include <stdint.h>

#include "reldisp-core.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RELDISP_CANVAS_MAX_PLANES 4

/* What a byte of a sample carries. */
typedef enum
{
  RELDISP_CHANNEL_NONE = 0,     /* padding: written as 255 */
  RELDISP_CHANNEL_Y,
  RELDISP_CHANNEL_U,
  RELDISP_CHANNEL_V,
  RELDISP_CHANNEL_R,
  RELDISP_CHANNEL_G,
  RELDISP_CHANNEL_B,
  RELDISP_CHANNEL_A
} ReldispChannel;

typedef struct
{
  uint8_t *data;
  int stride;
  /* Bytes per sample, 1 to 4; channels[i] says what byte i carries. */
  int sample_size;
  ReldispChannel channels[4];
  /* Subsampling: a frame coordinate maps to coordinate >> shift here. */
  int shift_x;
  int shift_y;
} ReldispCanvasPlane;

typedef struct
{
  int width;
  int height;
  int n_planes;
  ReldispCanvasPlane planes[RELDISP_CANVAS_MAX_PLANES];
} ReldispCanvas;

/* Colours are 0xRRGGBB; YUV planes get BT.601 limited-range values. */
RELDISP_CORE_API ReldispStatus reldisp_canvas_validate (const ReldispCanvas *
    canvas, const char **message);

/* Coordinates are frame pixels and may be fractional; shapes are clipped. */
RELDISP_CORE_API void reldisp_canvas_line (const ReldispCanvas * canvas,
    double x0, double y0, double x1, double y1, uint32_t rgb, int thickness);

RELDISP_CORE_API void reldisp_canvas_rectangle (const ReldispCanvas * canvas,
    double x0, double y0, double x1, double y1, uint32_t rgb, int thickness);

RELDISP_CORE_API void reldisp_canvas_fill (const ReldispCanvas * canvas,
    int x, int y, int width, int height, uint32_t rgb);

/* One line of text with its top-left corner at (x, y), on a filled backing
 * box of the given colour so that it stays legible on any picture. */
RELDISP_CORE_API void reldisp_canvas_label (const ReldispCanvas * canvas,
    int x, int y, const char *text, double scale, uint32_t rgb,
    uint32_t backing_rgb);

/* Copies an 8-bit grey plane (width x height) to (x, y): grey into Y or into
 * R, G and B; U and V become neutral. */
RELDISP_CORE_API void reldisp_canvas_put_grey (const ReldispCanvas * canvas,
    int x, int y, const uint8_t * grey, int grey_stride, int width,
    int height);

#ifdef __cplusplus
}
#endif

#endif /* RELDISP_CANVAS_H */
