// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
/* gst-mcvolume: volume of irregularly shaped food products from five
 * calibrated cameras by the Monte Carlo method. One plugin, four elements. */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <gst/gst.h>

#include "gstmcvolume.h"
#include "gstmcvmqttsink.h"
#include "gstmcvscenesrc.h"
#include "gstsilhouettesegment.h"

static gboolean
plugin_init (GstPlugin * plugin)
{
  gboolean ok = FALSE;
  ok |= GST_ELEMENT_REGISTER (silhouettesegment, plugin);
  ok |= GST_ELEMENT_REGISTER (mcvolume, plugin);
  ok |= GST_ELEMENT_REGISTER (mcvscenesrc, plugin);
  ok |= GST_ELEMENT_REGISTER (mcvmqttsink, plugin);
  return ok;
}

GST_PLUGIN_DEFINE (GST_VERSION_MAJOR, GST_VERSION_MINOR, mcvolume,
    "Monte Carlo volume measurement of food products from calibrated cameras",
    plugin_init, VERSION, GST_LICENSE, GST_PACKAGE_NAME, GST_PACKAGE_ORIGIN)
