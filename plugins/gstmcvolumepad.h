/* SPDX-License-Identifier: LGPL-2.1-or-later
 * Copyright (C) 2026 gst-mcvolume developers */
/* gst-mcvolume
 *
 * mcvolume's sink pad: one camera's silhouettes and the calibration that
 * goes with them. The pad resolves its camera when the element starts and
 * checks every caps against it; the element reads the result (PadState)
 * from the streaming thread.
 */
#pragma once

#include "gstmcvolume.h"

#include <gst/video/video.h>

#include "core/camera.h"

#include <string>
#include <vector>

/* The pad's calibration as resolved at start() and completed at caps. */
struct PadState
{
  mcv::Camera camera;
  bool camera_from_file = false;  /* the image size is fixed by the file */
  bool have_camera = false;
  std::string source;             /* where the camera came from, for messages */
  GstVideoInfo info;
  bool have_info = false;
};

struct _GstMcVolumePad
{
  GstAggregatorPad parent;

  /* settings, under the object lock */
  gchar *calibration;
  GValue camera_matrix;
  GValue distortion;
  GValue rotation;
  GValue translation;
  GstMcVolumeRole role;

  /* streaming state, touched by start() and the streaming thread */
  PadState *state;
};

GType gst_mcvolume_role_get_type (void);

/* N of a pad named sink_N, or -1. */
gint gst_mcvolume_pad_index (GstPad * pad);

/* Whether the pad is set to be the top camera (role=top). */
gboolean gst_mcvolume_pad_is_top (GstMcVolumePad * pad);

/* Resolves the pad's camera when the element starts: its own calibration
 * file, its inline matrices (completed by the image size at caps), or the
 * rig's camera_N. On failure posts an error on `element` naming the pad and
 * the file, and returns FALSE. */
gboolean gst_mcvolume_pad_resolve_camera (GstMcVolumePad * pad, GstElement * element,
    const std::vector<mcv::Camera> &rig, const std::string &rig_file);

/* New caps on the pad: GRAY8, of the size its calibration is for, and
 * within the sub-pixel mask budget when soft masks are used. On failure
 * posts an error on `element` naming the pad and returns FALSE. */
gboolean gst_mcvolume_pad_take_caps (GstMcVolumePad * pad, GstElement * element,
    GstCaps * caps, gboolean soft_masks, guint subpixel);
