/* Skeleton: being replaced by the real aggregator. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif
#include "gstmcvolume.h"

struct _GstMcVolume
{
  GstAggregator parent;
};

G_DEFINE_TYPE (GstMcVolume, gst_mcvolume, GST_TYPE_AGGREGATOR);
GST_ELEMENT_REGISTER_DEFINE (mcvolume, "mcvolume", GST_RANK_NONE, GST_TYPE_MCVOLUME);

static void
gst_mcvolume_class_init (GstMcVolumeClass * klass)
{
  gst_element_class_set_static_metadata (GST_ELEMENT_CLASS (klass), "Monte Carlo volume",
      "Filter/Analyzer/Video", "Measures volume from calibrated silhouettes", "gst-mcvolume");
}

static void
gst_mcvolume_init (GstMcVolume *)
{
}
