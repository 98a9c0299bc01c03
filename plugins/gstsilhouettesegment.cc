/* Skeleton: replaced by the real element (owner: segmentation work). */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif
#include "gstsilhouettesegment.h"

struct _GstSilhouetteSegment
{
  GstVideoFilter parent;
};

G_DEFINE_TYPE (GstSilhouetteSegment, gst_silhouettesegment, GST_TYPE_VIDEO_FILTER);
GST_ELEMENT_REGISTER_DEFINE (silhouettesegment, "silhouettesegment", GST_RANK_NONE,
    GST_TYPE_SILHOUETTESEGMENT);

static void
gst_silhouettesegment_class_init (GstSilhouetteSegmentClass * klass)
{
  gst_element_class_set_static_metadata (GST_ELEMENT_CLASS (klass), "Silhouette segmentation",
      "Filter/Analyzer/Video", "Segments an object from the belt into a mask", "gst-mcvolume");
}

static void
gst_silhouettesegment_init (GstSilhouetteSegment *)
{
}
