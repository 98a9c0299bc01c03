#pragma once

#include <gst/video/gstvideofilter.h>

G_BEGIN_DECLS

#define GST_TYPE_SILHOUETTESEGMENT (gst_silhouettesegment_get_type ())
G_DECLARE_FINAL_TYPE (GstSilhouetteSegment, gst_silhouettesegment, GST, SILHOUETTESEGMENT, GstVideoFilter)

GST_ELEMENT_REGISTER_DECLARE (silhouettesegment);

G_END_DECLS
