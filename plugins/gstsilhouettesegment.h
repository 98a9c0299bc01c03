/* SPDX-License-Identifier: LGPL-2.1-or-later
 * Copyright (C) 2026 gst-mcvolume developers */
/* gst-mcvolume
 *
 * silhouettesegment: segments the object on the belt into a GRAY8 mask.
 */
#pragma once

#include <gst/video/gstvideofilter.h>

G_BEGIN_DECLS

/**
 * GstMcVolumeSilhouetteSegmentMethod:
 * @GST_SILHOUETTE_SEGMENT_METHOD_ITERATIVE: Gonzalez & Woods' iterative
 *   (isodata) threshold, the paper's
 * @GST_SILHOUETTE_SEGMENT_METHOD_OTSU: Otsu's threshold
 * @GST_SILHOUETTE_SEGMENT_METHOD_FIXED: the `threshold` property
 *
 * How the threshold is chosen.
 */
typedef enum
{
  GST_SILHOUETTE_SEGMENT_METHOD_ITERATIVE = 0,
  GST_SILHOUETTE_SEGMENT_METHOD_OTSU = 1,
  GST_SILHOUETTE_SEGMENT_METHOD_FIXED = 2,
} GstMcVolumeSilhouetteSegmentMethod;

#define GST_TYPE_SILHOUETTE_SEGMENT_METHOD (gst_silhouette_segment_method_get_type ())
GType gst_silhouette_segment_method_get_type (void);

#define GST_TYPE_SILHOUETTESEGMENT (gst_silhouettesegment_get_type ())
G_DECLARE_FINAL_TYPE (GstMcVolumeSilhouetteSegment, gst_silhouettesegment, GST, SILHOUETTESEGMENT, GstVideoFilter)

GST_ELEMENT_REGISTER_DECLARE (silhouettesegment);

G_END_DECLS
