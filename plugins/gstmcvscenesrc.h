/* SPDX-License-Identifier: LGPL-2.1-or-later
 * Copyright (C) 2026 gst-mcvolume developers */
/* gst-mcvolume
 *
 * mcvscenesrc: renders one calibrated camera's view of a synthetic object of
 * known volume on the belt (the paper's "simulation").
 */
#pragma once

#include <gst/base/gstpushsrc.h>

G_BEGIN_DECLS

#define GST_TYPE_MCVSCENESRC (gst_mcvscenesrc_get_type ())
G_DECLARE_FINAL_TYPE (GstMcVolumeSceneSrc, gst_mcvscenesrc, GST, MCVSCENESRC, GstPushSrc)

typedef enum
{
  GST_MCVSCENESRC_SHAPE_SPHERE,
  GST_MCVSCENESRC_SHAPE_ELLIPSOID,
  GST_MCVSCENESRC_SHAPE_SUPERQUADRIC,
  GST_MCVSCENESRC_SHAPE_MESH,
} GstMcVolumeSceneSrcShape;

typedef enum
{
  GST_MCVSCENESRC_STYLE_SIMPLE,
  GST_MCVSCENESRC_STYLE_REALISTIC,
} GstMcVolumeSceneSrcStyle;

typedef enum
{
  GST_MCVSCENESRC_OUTPUT_IMAGE,
  GST_MCVSCENESRC_OUTPUT_MASK,
  GST_MCVSCENESRC_OUTPUT_BACKGROUND,
} GstMcVolumeSceneSrcOutput;

GType gst_mcvscenesrc_shape_get_type (void);
GType gst_mcvscenesrc_style_get_type (void);
GType gst_mcvscenesrc_output_get_type (void);

GST_ELEMENT_REGISTER_DECLARE (mcvscenesrc);

G_END_DECLS
