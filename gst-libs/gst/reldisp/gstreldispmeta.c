/* SPDX-License-Identifier: LGPL-2.1-or-later */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <string.h>

#include <gst/video/video.h>

#include "reldisp.h"

static const gchar *reldisp_meta_tags[] = {
  GST_META_TAG_VIDEO_STR,
  GST_META_TAG_VIDEO_SIZE_STR,
  NULL
};

GType
gst_reldisp_meta_api_get_type (void)
{
  static GType type = 0;

  if (g_once_init_enter (&type)) {
    GType t = gst_meta_api_type_register ("GstRelDispMetaAPI",
        reldisp_meta_tags);
    g_once_init_leave (&type, t);
  }
  return type;
}

static void
clear_box (gdouble box[4])
{
  box[0] = box[1] = box[2] = box[3] = -1.0;
}

static gboolean
gst_reldisp_meta_init (GstMeta * meta, G_GNUC_UNUSED gpointer params,
    G_GNUC_UNUSED GstBuffer * buffer)
{
  GstRelDispMeta *m = (GstRelDispMeta *) meta;

  /* Everything after the GstMeta header starts cleared. */
  memset ((guint8 *) m + sizeof (GstMeta), 0,
      sizeof (GstRelDispMeta) - sizeof (GstMeta));
  clear_box (m->left_box);
  clear_box (m->right_box);
  clear_box (m->left_frame_box);
  clear_box (m->right_frame_box);
  return TRUE;
}

guint
gst_reldisp_meta_get_n_objects (const GstRelDispMeta * meta)
{
  g_return_val_if_fail (meta != NULL, 0);
  return MIN (meta->n_objects, GST_RELDISP_MAX_OBJECTS);
}

const GstRelDispObject *
gst_reldisp_meta_get_object (const GstRelDispMeta * meta, guint index)
{
  g_return_val_if_fail (meta != NULL, NULL);
  if (index >= gst_reldisp_meta_get_n_objects (meta))
    return NULL;
  return &meta->objects[index];
}

static void
scale_box (gdouble box[4], gdouble sx, gdouble sy)
{
  if (box[0] < 0)
    return;
  box[0] *= sx;
  box[2] *= sx;
  box[1] *= sy;
  box[3] *= sy;
}

static gboolean
gst_reldisp_meta_transform (GstBuffer * dest, GstMeta * meta,
    G_GNUC_UNUSED GstBuffer * buffer, GQuark type, gpointer data)
{
  GstRelDispMeta *src = (GstRelDispMeta *) meta;
  GstRelDispMeta *dst;

  if (GST_META_TRANSFORM_IS_COPY (type)) {
    GstMetaTransformCopy *copy = data;

    /* A region copy no longer holds the picture the boxes refer to. */
    if (copy->region)
      return FALSE;
  } else if (!GST_VIDEO_META_TRANSFORM_IS_SCALE (type)) {
    return FALSE;
  }

  dst = gst_buffer_add_reldisp_meta (dest);
  if (!dst)
    return FALSE;
  memcpy ((guint8 *) dst + sizeof (GstMeta), (guint8 *) src + sizeof (GstMeta),
      sizeof (GstRelDispMeta) - sizeof (GstMeta));

  if (GST_VIDEO_META_TRANSFORM_IS_SCALE (type)) {
    GstVideoMetaTransform *trans = data;
    gint in_w = GST_VIDEO_INFO_WIDTH (trans->in_info);
    gint in_h = GST_VIDEO_INFO_HEIGHT (trans->in_info);

    if (in_w > 0 && in_h > 0) {
      gdouble sx = (gdouble) GST_VIDEO_INFO_WIDTH (trans->out_info) / in_w;
      gdouble sy = (gdouble) GST_VIDEO_INFO_HEIGHT (trans->out_info) / in_h;

      scale_box (dst->left_frame_box, sx, sy);
      scale_box (dst->right_frame_box, sx, sy);
    }
  }
  return TRUE;
}

const GstMetaInfo *
gst_reldisp_meta_get_info (void)
{
  static const GstMetaInfo *info = NULL;

  if (g_once_init_enter ((GstMetaInfo **) & info)) {
    const GstMetaInfo *mi = gst_meta_register (GST_RELDISP_META_API_TYPE,
        "GstRelDispMeta", sizeof (GstRelDispMeta),
        gst_reldisp_meta_init, NULL, gst_reldisp_meta_transform);
    g_once_init_leave ((GstMetaInfo **) & info, (GstMetaInfo *) mi);
  }
  return info;
}

const GstMetaInfo *
gst_reldisp_custom_meta_get_info (void)
{
  static const GstMetaInfo *info = NULL;

  if (g_once_init_enter ((GstMetaInfo **) & info)) {
    /* No tags: copied by every transform, and its values are in camera
     * pixels, which scaling the output does not change. */
    static const gchar *no_tags[] = { NULL };
    const GstMetaInfo *mi = gst_meta_register_custom
        (GST_RELDISP_CUSTOM_META_NAME, no_tags, NULL, NULL, NULL);
    g_once_init_leave ((GstMetaInfo **) & info, (GstMetaInfo *) mi);
  }
  return info;
}

GstRelDispMeta *
gst_buffer_get_reldisp_meta (GstBuffer * buffer)
{
  g_return_val_if_fail (GST_IS_BUFFER (buffer), NULL);

  return (GstRelDispMeta *) gst_buffer_get_meta (buffer,
      GST_RELDISP_META_API_TYPE);
}

GstRelDispMeta *
gst_buffer_add_reldisp_meta (GstBuffer * buffer)
{
  g_return_val_if_fail (GST_IS_BUFFER (buffer), NULL);

  return (GstRelDispMeta *) gst_buffer_add_meta (buffer,
      GST_RELDISP_META_INFO, NULL);
}
