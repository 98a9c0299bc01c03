/* SPDX-License-Identifier: LGPL-2.1-or-later
 * Copyright (C) 2026 gst-mcvolume developers */
/* gst-mcvolume
 *
 * mcvmqttsink: publishes mcvolume's records to an MQTT broker, through a
 * local SQLite spool that keeps them while the broker cannot be reached.
 */
#pragma once

#include <gst/base/gstbasesink.h>

G_BEGIN_DECLS

#define GST_TYPE_MCVMQTTSINK (gst_mcvmqttsink_get_type ())
G_DECLARE_FINAL_TYPE (GstMcVolumeMqttSink, gst_mcvmqttsink, GST, MCVMQTTSINK, GstBaseSink)

GST_ELEMENT_REGISTER_DECLARE (mcvmqttsink);

G_END_DECLS
