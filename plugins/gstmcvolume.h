#pragma once

#include <gst/base/gstaggregator.h>

G_BEGIN_DECLS

#define GST_TYPE_MCVOLUME (gst_mcvolume_get_type ())
G_DECLARE_FINAL_TYPE (GstMcVolume, gst_mcvolume, GST, MCVOLUME, GstAggregator)

GST_ELEMENT_REGISTER_DECLARE (mcvolume);

G_END_DECLS
