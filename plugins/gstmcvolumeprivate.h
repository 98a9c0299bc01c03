/* SPDX-License-Identifier: LGPL-2.1-or-later
 * Copyright (C) 2026 gst-mcvolume developers */
/* gst-mcvolume
 *
 * What mcvolume's two halves share: the element and its properties
 * (gstmcvolume.cc) and the streaming side that forms each set of frames,
 * has lib measure it and emits the records (gstmcvolumeset.cc).
 */
#pragma once

#include "gstmcvolume.h"
#include "gstmcvolumepad.h"

#include <gst/video/video.h>

#include "core/frame_set.h"

#include <atomic>
#include <memory>
#include <string>
#include <vector>

GST_DEBUG_CATEGORY_EXTERN (gst_mcvolume_debug);

struct Settings
{
  std::string rig;
  guint64 points = 100000;
  GstMcVolumeSampler sampler = GST_MCVOLUME_SAMPLER_SOBOL;
  guint64 seed = 0;
  gdouble adjustment = 1.0;
  GstMcVolumeBounds bounds = GST_MCVOLUME_BOUNDS_TIGHT;
  gboolean post_messages = TRUE;
  gboolean gap_buffers = FALSE;
  GstClockTime sync_tolerance = 0;      /* 0: half a frame */
  guint min_views = 2;
  gdouble density = 0.0;
  GstMcVolumeTrigger trigger = GST_MCVOLUME_TRIGGER_EVERY_SET;
  GstMcVolumeCombine combine = GST_MCVOLUME_COMBINE_MEDIAN;
  guint border_margin = 4;
  guint min_object_area = 200;
  gdouble track_gate = 30.0;
  guint max_passage_views = 240;        /* mcv::PassageParams::max_views */
  GstMcVolumeMethod method = GST_MCVOLUME_METHOD_MONTE_CARLO;
  guint64 voxels = 100000;
  guint64 cells = 32768;
  gboolean soft_masks = FALSE;
  guint subpixel = 1;
  gdouble target_rel_error = 0.0;
  guint64 max_points = 10000000;
  gboolean check_views = TRUE;
  std::string lane_id = "lane0";
  GstClockTime stats_interval = 0;      /* 0: no periodic mcvolume-stats message */
};

/* What happened to one pad's frames, for the stats property and for
 * warnings that come once per episode. */
struct PadCounters
{
  guint64 frames = 0;           /* frames that took part in a set */
  guint64 dropped = 0;          /* frames dropped as older than their set */
  guint64 gaps = 0;             /* GAP events or empty buffers: no frame */
  guint64 missing = 0;          /* sets measured without this pad */
  guint out_of_step = 0;        /* consecutive sets this pad was out of step */
  bool warned = false;          /* warned about this out-of-step episode */
};

/* The stats property: counters copied out under the object lock. */
struct Stats
{
  guint64 sets = 0, skipped = 0, dropped = 0, records = 0, cancelled = 0;
  guint64 objects = 0;                  /* objects followed now (per-object) */
  GstClockTime last_running_time = GST_CLOCK_TIME_NONE;
  std::string last_utc;                 /* capture time of the last set measured */
  std::string calibration;              /* the calibration-hash property */
  std::vector<std::string> names;
  std::vector<PadCounters> pads;
};

struct State
{
  std::vector<GstMcVolumePad *> pads;   /* frozen at start(), sink order */
  std::vector<PadCounters> counters;    /* one per pad, in pads' order */
  guint64 dropped = 0;                  /* frames dropped as unmatched */
  guint64 skipped = 0;                  /* sets with fewer than min-views */
  guint64 records = 0;                  /* records emitted */
  guint64 cancelled = 0;                /* measurements stopped by a flush or stop */
  gint top_slot = -1;                   /* the top camera's pad (find_top_slot) */
  bool warned_no_top = false;           /* per-object sets without the top view */
  bool warned_gate = false;             /* per-object: objects moving beyond track-gate */
  std::vector<GstMcVolumePad *> ended;  /* pads warned about ending early */
  /* Measures the sets (lib): counts them, follows objects. */
  std::unique_ptr<mcv::FrameSetMeasurer> measurer = std::make_unique<mcv::FrameSetMeasurer> ();
  GstClockTime last_duration = GST_CLOCK_TIME_NONE;
  /* The records' utc without a reference timestamp (set_utc_us): at the
   * first set, the time of the element's clock (utc_by_clock), or the set's
   * running time (prerolling, no clock yet), against the real time. */
  bool utc_anchored = false;
  bool utc_by_clock = false;
  std::shared_ptr<GstClock> utc_clock;
  GstClockTime utc_clock_at = GST_CLOCK_TIME_NONE;
  gint64 utc_real_at_us = 0;
  bool video_out = false;               /* src negotiated video/x-raw */
  GstVideoInfo out_info;
};

struct _GstMcVolume
{
  GstAggregator parent;

  Settings *settings;   /* under the object lock */
  State *state;         /* start()/stop() and the streaming thread */
  Stats *stats;         /* under the object lock: a copy of the state's counters */
  /* Set on a flush or on going to READY: a measurement under way stops at
   * its next chunk of points (mcv::Cancelled). */
  std::atomic<bool> *cancel;
  /* The periodic mcvolume-stats message while PLAYING (stats-interval);
   * under the object lock. */
  GstClockID stats_id;
};

struct Head
{
  GstMcVolumePad *pad;
  GstBuffer *buffer;            /* owned */
  GstClockTime running_time;
  GstClockTime pts;
  size_t slot;                  /* index in State::pads */
  bool gap;                     /* no frame: a GAP or an empty buffer */
};

/* A pad whose frames fall outside the other cameras' sets set after set
 * is out of step: said once per episode, with the offset. A camera one
 * frame off at start-up is not an episode. */
#define MCV_OUT_OF_STEP_SETS 3

/* The element's enum types (gstmcvolumeenums.cc), equal to lib's. */
GType gst_mcvolume_sampler_get_type (void);
GType gst_mcvolume_bounds_get_type (void);
GType gst_mcvolume_trigger_get_type (void);
GType gst_mcvolume_combine_get_type (void);
GType gst_mcvolume_method_get_type (void);

/* Copies the streaming state's counters for the stats property. */
void gst_mcvolume_publish_stats (GstMcVolume * self);

/* Hashes the pads' cameras (calib/fingerprint.h) into the stats'
 * calibration: at start, and as each inline camera gets its size from caps. */
void gst_mcvolume_update_calibration (GstMcVolume * self);

/* GstAggregator::aggregate: one set of frames. */
GstFlowReturn gst_mcvolume_aggregate (GstAggregator * agg, gboolean timeout);
