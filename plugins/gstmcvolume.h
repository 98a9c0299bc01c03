/* SPDX-License-Identifier: LGPL-2.1-or-later
 * Copyright (C) 2026 gst-mcvolume developers */
/* mcvolume: the synchronizing aggregator that measures volume from the
 * silhouettes of two or more calibrated cameras. */
#pragma once

#include <gst/base/gstaggregator.h>

G_BEGIN_DECLS

#define GST_TYPE_MCVOLUME_PAD (gst_mcvolume_pad_get_type ())
G_DECLARE_FINAL_TYPE (GstMcVolumePad, gst_mcvolume_pad, GST, MCVOLUME_PAD, GstAggregatorPad)

#define GST_TYPE_MCVOLUME (gst_mcvolume_get_type ())
G_DECLARE_FINAL_TYPE (GstMcVolume, gst_mcvolume, GST, MCVOLUME, GstAggregator)

typedef enum
{
  GST_MCVOLUME_ROLE_AUTO,
  GST_MCVOLUME_ROLE_TOP,
  GST_MCVOLUME_ROLE_SIDE,
} GstMcVolumeRole;

typedef enum
{
  GST_MCVOLUME_SAMPLER_RANDOM,
  GST_MCVOLUME_SAMPLER_SOBOL,
} GstMcVolumeSampler;

typedef enum
{
  GST_MCVOLUME_BOUNDS_PAPER,
  GST_MCVOLUME_BOUNDS_TIGHT,
} GstMcVolumeBounds;

typedef enum
{
  GST_MCVOLUME_TRIGGER_EVERY_SET,
  GST_MCVOLUME_TRIGGER_PER_OBJECT,
} GstMcVolumeTrigger;

typedef enum
{
  GST_MCVOLUME_COMBINE_MEDIAN,
  GST_MCVOLUME_COMBINE_MEAN,
  GST_MCVOLUME_COMBINE_PASSAGE,
} GstMcVolumeCombine;

typedef enum
{
  GST_MCVOLUME_METHOD_MONTE_CARLO,
  GST_MCVOLUME_METHOD_CARVING,
  GST_MCVOLUME_METHOD_STRATIFIED,
} GstMcVolumeMethod;

GST_ELEMENT_REGISTER_DECLARE (mcvolume);

G_END_DECLS
