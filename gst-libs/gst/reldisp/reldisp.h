/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * GstRelDispMeta: the relative disparity measured by the reldisp element,
 * attached to every buffer it outputs.
 */

#ifndef __GST_RELDISP_H__
#define __GST_RELDISP_H__

#include <gst/gst.h>

G_BEGIN_DECLS

#ifndef GST_RELDISP_API
# if defined(BUILDING_GST_RELDISP) && defined(__GNUC__)
#  define GST_RELDISP_API __attribute__ ((visibility ("default"))) extern
# else
#  define GST_RELDISP_API extern
# endif
#endif

#define GST_RELDISP_META_API_TYPE (gst_reldisp_meta_api_get_type ())
#define GST_RELDISP_META_INFO (gst_reldisp_meta_get_info ())

/**
 * GST_RELDISP_CUSTOM_META_NAME:
 *
 * The name of the #GstCustomMeta that mirrors #GstRelDispMeta as a
 * #GstStructure (named "reldisp", with the fields of the element message),
 * for bindings without introspection data:
 * `buffer.get_custom_meta ("GstRelDispCustomMeta").get_structure ()` in
 * Python.
 */
#define GST_RELDISP_CUSTOM_META_NAME "GstRelDispCustomMeta"

typedef struct _GstRelDispMeta GstRelDispMeta;

/**
 * GST_RELDISP_MAX_OBJECTS:
 *
 * The most objects a #GstRelDispMeta holds.
 */
#define GST_RELDISP_MAX_OBJECTS 16

/**
 * GstRelDispObject:
 * @id: stable while the object is tracked from frame to frame (1, 2, ...)
 * @age: frames this id has been seen in
 * @valid: at least one conjugate pair was measured
 * @disparity: mean of the valid pairs, smoothed over time when the element's
 *   smoothing is on (camera pixels)
 * @raw_disparity: this frame's mean of the valid pairs, unsmoothed
 * @leftmost_valid: the left-most pair was measured
 * @rightmost_valid: the right-most pair was measured
 * @leftmost_disparity: left camera's left-most x minus the right camera's
 * @rightmost_disparity: the same for the right-most points
 * @relative_distance: (W/2) / (@disparity + disparity-offset), +inf when not
 *   positive
 * @distance: metres, when the meta's @has_distance
 * @vertical_offset: left minus right top/bottom edges (their mean, or where
 *   they differ by more than 2 px the one nearer the cameras' offset),
 *   camera pixels
 * @left_box: x0, y0, x1, y1 of the object in the left camera, camera pixels
 * @right_box: the same in the right camera
 * @confidence: how sure the measurement is, 0..1 (0 when not valid): the
 *   two regions' agreement as one thing, times how well the extremity pairs
 *   are borne out (by each other, or by the pictures at each extremity),
 *   times 0.7 with one valid pair
 * @held: frames since the object was last measured (0 when measured in this
 *   frame, or never).  A held object is not valid; its @disparity,
 *   @relative_distance and @distance are those of its last measurement
 *   (the element's hold-time).
 *
 * One moving object seen by both cameras.
 */
typedef struct
{
  guint id;
  guint age;
  gboolean valid;
  gdouble disparity;
  gdouble raw_disparity;
  gboolean leftmost_valid;
  gboolean rightmost_valid;
  gdouble leftmost_disparity;
  gdouble rightmost_disparity;
  gdouble relative_distance;
  gdouble distance;
  gdouble vertical_offset;
  gdouble left_box[4];
  gdouble right_box[4];
  gdouble confidence;
  guint held;
} GstRelDispObject;

/**
 * GstRelDispMeta:
 * @meta: parent #GstMeta
 * @valid: at least one conjugate pair was measured on this frame
 * @disparity: mean of the valid pairs' disparities, in camera pixels
 * @leftmost_valid: the left-most pair was measured
 * @rightmost_valid: the right-most pair was measured
 * @leftmost_disparity: left camera's left-most x minus the right camera's
 * @rightmost_disparity: the same for the right-most points
 * @relative_distance: (W/2) / (disparity + disparity-offset): proportional to
 *   the distance, +inf when the corrected disparity is not positive
 * @has_distance: @distance is known (baseline and hfov were set)
 * @distance: metres, when @has_distance
 * @vertical_offset: left minus right top/bottom extremities (their mean, or
 *   where they differ by more than 2 px the one nearer the cameras' offset),
 *   camera pixels
 * @left_motion: the left camera saw motion; @left_box is set
 * @right_motion: the right camera saw motion; @right_box is set
 * @left_box: x0, y0, x1, y1 of the left camera's motion, camera pixels
 * @right_box: the same for the right camera
 * @camera_width: width of the cameras' frames the pixel values refer to
 * @camera_height: height of the cameras' frames
 * @left_frame_box: @left_box in this buffer's own frame coordinates (where
 *   the view is in the output picture); rescaled when the buffer is scaled.
 *   All -1 when the left view is not in the picture.
 * @right_frame_box: the same for the right camera
 * @brightness_change: a camera's whole picture changed brightness
 *   (auto-exposure, flicker); nothing is measured on such a frame
 * @n_objects: how many of @objects are set
 * @objects: every object seen by both cameras, nearest valid first; the
 *   top-level fields above describe the first one (boxes: its boxes, or
 *   each camera's whole motion when there is no object).  Read them with
 *   gst_reldisp_meta_get_object().
 * @vertical_offset_known: @vertical_offset_estimate is set
 * @vertical_offset_estimate: running estimate of how much lower the left
 *   picture lies than the right one (px), from the objects so far
 * @far_known: @far_disparity is set
 * @far_disparity: the disparity of the farthest movers seen (px); a point
 *   at infinity shows at most this, so a negative value means the cameras
 *   toe in by at least that much
 * @confidence: the first object's confidence (see #GstRelDispObject)
 *
 * Values are those of the reldisp element message for the same frame.
 */
struct _GstRelDispMeta
{
  GstMeta meta;

  gboolean valid;
  gdouble disparity;
  gboolean leftmost_valid;
  gboolean rightmost_valid;
  gdouble leftmost_disparity;
  gdouble rightmost_disparity;
  gdouble relative_distance;
  gboolean has_distance;
  gdouble distance;
  gdouble vertical_offset;

  gboolean left_motion;
  gboolean right_motion;
  gdouble left_box[4];
  gdouble right_box[4];
  gint camera_width;
  gint camera_height;

  gdouble left_frame_box[4];
  gdouble right_frame_box[4];

  gboolean brightness_change;

  guint n_objects;
  GstRelDispObject objects[GST_RELDISP_MAX_OBJECTS];

  gboolean vertical_offset_known;
  gdouble vertical_offset_estimate;
  gboolean far_known;
  gdouble far_disparity;
  gdouble confidence;

  /*< private >*/
  gpointer _gst_reserved[GST_PADDING_LARGE];
};

GST_RELDISP_API
GType gst_reldisp_meta_api_get_type (void);

GST_RELDISP_API
const GstMetaInfo *gst_reldisp_meta_get_info (void);

/* Registers the GstCustomMeta mirror; safe to call more than once. */
GST_RELDISP_API
const GstMetaInfo *gst_reldisp_custom_meta_get_info (void);

/**
 * gst_buffer_get_reldisp_meta:
 * @buffer: a #GstBuffer
 *
 * Returns: (transfer none) (nullable): the #GstRelDispMeta on @buffer
 */
GST_RELDISP_API
GstRelDispMeta *gst_buffer_get_reldisp_meta (GstBuffer * buffer);

/* Adds a meta with every value cleared (valid = FALSE, boxes -1). */
GST_RELDISP_API
GstRelDispMeta *gst_buffer_add_reldisp_meta (GstBuffer * buffer);

/**
 * gst_reldisp_meta_get_n_objects:
 * @meta: a #GstRelDispMeta
 *
 * Returns: how many objects @meta describes
 */
GST_RELDISP_API
guint gst_reldisp_meta_get_n_objects (const GstRelDispMeta * meta);

/**
 * gst_reldisp_meta_get_object:
 * @meta: a #GstRelDispMeta
 * @index: 0 for the nearest valid object, up to n_objects - 1
 *
 * Returns: (transfer none) (nullable): the object, or %NULL when @index is
 *   out of range
 */
GST_RELDISP_API
const GstRelDispObject *gst_reldisp_meta_get_object (const GstRelDispMeta *
    meta, guint index);

G_END_DECLS

#endif /* __GST_RELDISP_H__ */
