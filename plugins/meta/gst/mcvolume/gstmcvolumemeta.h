/* SPDX-License-Identifier: LGPL-2.1-or-later
 * Copyright (C) 2026 gst-mcvolume developers */
/* GstMcVolumeMeta: one volume measurement attached to mcvolume's output
 * buffers, for applications that read results in a pad probe or an appsink.
 * Fields are those of the measurement record (see docs/RECORD.md). */
#ifndef __GST_MCVOLUME_META_H__
#define __GST_MCVOLUME_META_H__

#include <gst/gst.h>

G_BEGIN_DECLS

#define GST_MCVOLUME_META_API_TYPE (gst_mcvolume_meta_api_get_type ())
#define GST_MCVOLUME_META_INFO (gst_mcvolume_meta_get_info ())

typedef struct _GstMcVolumeMeta GstMcVolumeMeta;

/**
 * GstMcVolumeMeta:
 * @meta: parent
 * @volume: volume in cm^3, adjustment applied
 * @stderr_: the estimator's standard error in cm^3 (adjustment applied)
 * @raw_volume: volume in cm^3 before the adjustment
 * @adjustment: the adjustment factor used
 * @points: points thrown into the box
 * @hits: points inside every silhouette
 * @box: bounding box x_l, x_u, y_l, y_u, z_l, z_u in mm (world frame)
 * @box_volume: box volume in cm^3
 * @views: number of views used
 * @complete: every view had a usable silhouette not cut by the image border
 * @object_id: the object's id, or -1 when none is assigned
 * @pts: PTS of the frame set
 * @running_time: running time of the frame set
 * @mass: mass in g, or a negative value when no density is set
 * @shared_views: views where the object's silhouette merges with a
 *   neighbour's (the record's shared-views names them); 0 when none
 */
struct _GstMcVolumeMeta
{
  GstMeta meta;

  gdouble volume;
  gdouble stderr_;
  gdouble raw_volume;
  gdouble adjustment;
  guint64 points;
  guint64 hits;
  gdouble box[6];
  gdouble box_volume;
  guint views;
  gboolean complete;
  gint64 object_id;
  GstClockTime pts;
  GstClockTime running_time;
  gdouble mass;
  guint shared_views;
};

GType gst_mcvolume_meta_api_get_type (void);
const GstMetaInfo *gst_mcvolume_meta_get_info (void);

/* Adds an empty meta (fields zero, object_id -1, mass -1, times NONE). */
GstMcVolumeMeta *gst_buffer_add_mcvolume_meta (GstBuffer * buffer);
/* The first GstMcVolumeMeta on the buffer, or NULL. */
GstMcVolumeMeta *gst_buffer_get_mcvolume_meta (GstBuffer * buffer);

G_END_DECLS

#endif /* __GST_MCVOLUME_META_H__ */
