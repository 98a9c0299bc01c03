/* Skeleton: replaced by the real element (owner: renderer work). */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif
#include "gstmcvscenesrc.h"

struct _GstMcvSceneSrc
{
  GstPushSrc parent;
};

G_DEFINE_TYPE (GstMcvSceneSrc, gst_mcvscenesrc, GST_TYPE_PUSH_SRC);
GST_ELEMENT_REGISTER_DEFINE (mcvscenesrc, "mcvscenesrc", GST_RANK_NONE, GST_TYPE_MCVSCENESRC);

static void
gst_mcvscenesrc_class_init (GstMcvSceneSrcClass * klass)
{
  gst_element_class_set_static_metadata (GST_ELEMENT_CLASS (klass), "Synthetic scene source",
      "Source/Video", "Renders one camera's view of a synthetic object", "gst-mcvolume");
}

static void
gst_mcvscenesrc_init (GstMcvSceneSrc *)
{
}
