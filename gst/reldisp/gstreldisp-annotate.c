/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * reldisp's drawing on a camera's view: each object's box and label, the
 * nearest object's extremities (the paper's Figure 2), the state of the
 * measurement and, once known, how the cameras are mounted.
 */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>

#include "gstreldisp-private.h"

#define COLOUR_VALID 0x30ff30
#define COLOUR_INVALID 0xff3030
#define COLOUR_BOX 0xffd000
#define COLOUR_TEXT 0xffffff
#define COLOUR_BACKING 0x000000

/* One colour per object id, bright enough on any picture. */
static guint32
colour_of_id (guint id)
{
  static const guint32 palette[] = {
    0x00c8ff, 0xff8c00, 0xd24bff, 0x00e08c, 0xff4b8c, 0x8cb4ff, 0xe6e600,
    0x4bffff
  };
  return palette[id % G_N_ELEMENTS (palette)];
}

void
gst_reldisp_annotate_view (const ReldispCanvas * canvas,
    const ReldispResult * result, const ReldispParams * params, gint camera,
    gint x_offset, gboolean has_distance)
{
  const ReldispCameraMotion *m = &result->cameras[camera];
  const ReldispObject *o = result->n_objects > 0 ? &result->objects[0] : NULL;
  const ReldispAlignment *alignment = &result->alignment;
  gint height = result->height;
  gint thickness = MAX (1, height / 240);
  gdouble scale = MAX (0.35, height / 960.0);
  gint line_height = (gint) (24 * scale) + 4;
  const gchar *name = camera == 0 ? "L" : "R";
  gchar label[160];
  guint i;

  if (m->motion && result->n_objects == 0) {
    /* Motion, but nothing both cameras agree on: the camera's box alone. */
    reldisp_canvas_rectangle (canvas, x_offset + m->x0, m->y0,
        x_offset + m->x1, m->y1, COLOUR_BOX, thickness);
  }
  /* Farthest first, so that the nearest object is drawn on top. */
  for (i = result->n_objects; i-- > 0;) {
    const ReldispObject *object = &result->objects[i];
    const ReldispCameraMotion *b = camera == 0 ? &object->left : &object->right;
    guint32 colour = colour_of_id (object->id);

    reldisp_canvas_rectangle (canvas, x_offset + b->x0, b->y0,
        x_offset + b->x1, b->y1, colour, thickness);
    if (i == 0) {
      /* The nearest object's extremities across the picture (the paper's
       * Figure 2): green where the pair was measured. */
      reldisp_canvas_line (canvas, x_offset + b->x0, 0, x_offset + b->x0,
          height, object->leftmost_valid ? COLOUR_VALID : COLOUR_INVALID,
          thickness);
      reldisp_canvas_line (canvas, x_offset + b->x1, 0, x_offset + b->x1,
          height, object->rightmost_valid ? COLOUR_VALID : COLOUR_INVALID,
          thickness);
    }
    if (object->held && has_distance && isfinite (object->distance))
      g_snprintf (label, sizeof (label), "#%u held %.2fm", object->id,
          object->distance);
    else if (object->held)
      g_snprintf (label, sizeof (label), "#%u held %.1fpx", object->id,
          object->disparity);
    else if (!object->valid)
      g_snprintf (label, sizeof (label), "#%u", object->id);
    else if (has_distance && isfinite (object->distance))
      g_snprintf (label, sizeof (label), "#%u %.2fm", object->id,
          object->distance);
    else
      g_snprintf (label, sizeof (label), "#%u %.1fpx", object->id,
          object->disparity);
    reldisp_canvas_label (canvas, x_offset + (gint) MAX (0.0, b->x0),
        (gint) MAX ((gdouble) line_height + 4, b->y0 - line_height), label,
        scale, COLOUR_TEXT, colour);
  }

  if (o && o->valid) {
    if (has_distance && isfinite (o->distance))
      g_snprintf (label, sizeof (label), "%s #%u d=%.2fpx Z=%.2fm", name,
          o->id, o->disparity, o->distance);
    else
      g_snprintf (label, sizeof (label), "%s #%u d=%.2fpx rel=%.2f", name,
          o->id, o->disparity, o->relative_distance);
  } else if (result->state == RELDISP_FRAME_STALE) {
    g_snprintf (label, sizeof (label), "%s waiting for both cameras", name);
  } else if (result->state != RELDISP_FRAME_ANALYSED) {
    g_snprintf (label, sizeof (label), "%s starting", name);
  } else if (m->brightness_change) {
    g_snprintf (label, sizeof (label), "%s brightness changed", name);
  } else if (!m->motion) {
    g_snprintf (label, sizeof (label), "%s no motion", name);
  } else {
    g_snprintf (label, sizeof (label), "%s not valid", name);
  }
  reldisp_canvas_label (canvas, x_offset + 4, 4, label, scale, COLOUR_TEXT,
      COLOUR_BACKING);

  /* How the cameras are mounted, once known: what to straighten.  Toe-in
   * is certain (and at least this much) only when even the farthest movers
   * show a negative disparity. */
  if (camera == RELDISP_CAMERA_LEFT) {
    gboolean toed_in = alignment->far_known && alignment->far_disparity < 0.0;
    gchar vertical[80] = "", toe_in[48] = "";

    if (gst_reldisp_vertical_offset_to_set (result, params))
      g_snprintf (vertical, sizeof (vertical), "vertical offset %.1fpx: "
          "set vertical-offset=%.1f ", alignment->vertical_offset,
          alignment->vertical_offset);
    else if (alignment->vertical_offset_known)
      /* No "-0.0" for straight cameras. */
      g_snprintf (vertical, sizeof (vertical), "vertical offset %.1fpx ",
          fabs (alignment->vertical_offset) < 0.05 ? 0.0 :
          alignment->vertical_offset);
    if (toed_in)
      g_snprintf (toe_in, sizeof (toe_in), "toe-in >= %.1fpx",
          -alignment->far_disparity);
    if (vertical[0] || toe_in[0]) {
      g_snprintf (label, sizeof (label), "%s%s", vertical, toe_in);
      reldisp_canvas_label (canvas, x_offset + 4, height - line_height - 4,
          label, scale, COLOUR_TEXT, COLOUR_BACKING);
    }
  }
}

/* Whether the estimated vertical offset is beyond what vertical-tolerance
 * allows for around the one set, with the estimate not used in its place:
 * then nothing can be measured until vertical-offset is set to it (or the
 * cameras are straightened). */
gboolean
gst_reldisp_vertical_offset_to_set (const ReldispResult * result,
    const ReldispParams * params)
{
  const ReldispAlignment *alignment = &result->alignment;

  return !params->estimate_vertical_offset &&
      alignment->vertical_offset_known &&
      fabs (alignment->vertical_offset - params->vertical_offset) >
      params->vertical_tolerance;
}
