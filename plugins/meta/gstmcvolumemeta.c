/* SPDX-License-Identifier: LGPL-2.1-or-later
 * Copyright (C) 2026 gst-mcvolume developers */
#include <gst/mcvolume/gstmcvolumemeta.h>

#include <string.h>

GType
gst_mcvolume_meta_api_get_type (void)
{
  static GType type = 0;
  /* No tags: the meta describes the scene, not the pixels, so generic
   * transforms (scaling, conversion) keep it. */
  static const gchar *tags[] = { NULL };

  if (g_once_init_enter (&type)) {
    GType t = gst_meta_api_type_register ("GstMcVolumeMetaAPI", tags);
    g_once_init_leave (&type, t);
  }
  return type;
}

static gboolean
mcvolume_meta_init (GstMeta * meta, gpointer params, GstBuffer * buffer)
{
  GstMcVolumeMeta *m = (GstMcVolumeMeta *) meta;
  (void) params;
  (void) buffer;

  memset ((guint8 *) m + sizeof (GstMeta), 0, sizeof (*m) - sizeof (GstMeta));
  m->adjustment = 1.0;
  m->object_id = -1;
  m->mass = -1.0;
  m->shared_views = 0;
  m->pts = GST_CLOCK_TIME_NONE;
  m->running_time = GST_CLOCK_TIME_NONE;
  return TRUE;
}

static gboolean
mcvolume_meta_transform (GstBuffer * dest, GstMeta * meta, GstBuffer * buffer,
    GQuark type, gpointer data)
{
  GstMcVolumeMeta *src = (GstMcVolumeMeta *) meta;
  GstMcVolumeMeta *dst;
  (void) buffer;
  (void) type;
  (void) data;

  /* Every transform (copy, scale, ...) keeps the measurement as it is. */
  dst = gst_buffer_add_mcvolume_meta (dest);
  if (!dst)
    return FALSE;
  memcpy ((guint8 *) dst + sizeof (GstMeta), (guint8 *) src + sizeof (GstMeta),
      sizeof (*dst) - sizeof (GstMeta));
  return TRUE;
}

const GstMetaInfo *
gst_mcvolume_meta_get_info (void)
{
  static const GstMetaInfo *info = NULL;

  if (g_once_init_enter ((GstMetaInfo **) & info)) {
    const GstMetaInfo *mi = gst_meta_register (GST_MCVOLUME_META_API_TYPE,
        "GstMcVolumeMeta", sizeof (GstMcVolumeMeta), mcvolume_meta_init,
        NULL, mcvolume_meta_transform);
    g_once_init_leave ((GstMetaInfo **) & info, (GstMetaInfo *) mi);
  }
  return info;
}

GstMcVolumeMeta *
gst_buffer_add_mcvolume_meta (GstBuffer * buffer)
{
  g_return_val_if_fail (GST_IS_BUFFER (buffer), NULL);
  return (GstMcVolumeMeta *) gst_buffer_add_meta (buffer, GST_MCVOLUME_META_INFO, NULL);
}

GstMcVolumeMeta *
gst_buffer_get_mcvolume_meta (GstBuffer * buffer)
{
  return (GstMcVolumeMeta *) gst_buffer_get_meta (buffer, GST_MCVOLUME_META_API_TYPE);
}
