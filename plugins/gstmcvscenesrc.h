#pragma once

#include <gst/base/gstpushsrc.h>

G_BEGIN_DECLS

#define GST_TYPE_MCVSCENESRC (gst_mcvscenesrc_get_type ())
G_DECLARE_FINAL_TYPE (GstMcvSceneSrc, gst_mcvscenesrc, GST, MCVSCENESRC, GstPushSrc)

GST_ELEMENT_REGISTER_DECLARE (mcvscenesrc);

G_END_DECLS
