// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
/* gst-mcvolume
 *
 * mcvolume's streaming side: the newest frame of each pad, which of them
 * form the set, the set measured by lib (core/frame_set.h), and the records
 * emitted as JSON lines or the operator's picture, with messages and metas.
 */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include "gstmcvolumeprivate.h"
#include <gst/mcvolume/gstmcvolumemeta.h>
#include "gstmcvrecord.h"

#include "core/annotate.h"
#include "core/cancel.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <new>
#include <string>
#include <vector>

#define GST_CAT_DEFAULT gst_mcvolume_debug

/* ---------------------------------------------------------------- output */


static GstClockTime
frame_duration (const PadState * ps, GstBuffer * buf)
{
  if (GST_BUFFER_DURATION_IS_VALID (buf))
    return GST_BUFFER_DURATION (buf);
  if (ps->have_info && ps->info.fps_n > 0)
    return gst_util_uint64_scale_int (GST_SECOND, ps->info.fps_d, ps->info.fps_n);
  return GST_CLOCK_TIME_NONE;
}

/* Negotiates the src caps once: JSON text unless downstream asks for video. */
static gboolean
gst_mcvolume_ensure_caps (GstMcVolume * self)
{
  GstAggregator *agg = GST_AGGREGATOR (self);
  if (gst_pad_has_current_caps (GST_AGGREGATOR_SRC_PAD (agg)))
    return TRUE;
  if (!gst_aggregator_negotiate (agg)) {
    GST_ELEMENT_ERROR (self, CORE, NEGOTIATION,
        ("Downstream accepts neither JSON records (text/x-raw, format=utf8) nor "
            "the annotated view (video/x-raw, format=BGRx)"), (NULL));
    return FALSE;
  }
  return TRUE;
}

static void
gst_mcvolume_post_record (GstMcVolume * self, const mcv::MeasurementRecord & rec)
{
  gst_element_post_message (GST_ELEMENT (self),
      gst_message_new_element (GST_OBJECT (self), mcv_record_to_structure (rec)));
}

static void
advance_position (GstAggregator * agg, GstClockTime pts, GstClockTime duration)
{
  GstSegment *seg = &GST_AGGREGATOR_PAD (agg->srcpad)->segment;
  if (!GST_CLOCK_TIME_IS_VALID (pts))
    return;
  GstClockTime end = pts + (GST_CLOCK_TIME_IS_VALID (duration) ? duration : 0);
  if (!GST_CLOCK_TIME_IS_VALID (seg->position) || end > seg->position)
    seg->position = end;
}

static GstFlowReturn
gst_mcvolume_push_record (GstMcVolume * self, const mcv::MeasurementRecord & rec,
    GstClockTime pts, GstClockTime duration, gboolean post)
{
  GstAggregator *agg = GST_AGGREGATOR (self);

  if (post)
    gst_mcvolume_post_record (self, rec);
  const std::string line = rec.ToJson () + "\n";
  GstBuffer *out = gst_buffer_new_memdup (line.data (), line.size ());
  GST_BUFFER_PTS (out) = pts;
  GST_BUFFER_DURATION (out) = duration;
  mcv_record_to_meta (rec, gst_buffer_add_mcvolume_meta (out));
  mcv_record_add_custom_meta (rec, out);
  advance_position (agg, pts, duration);
  self->state->records++;
  return gst_aggregator_finish_buffer (agg, out);
}

/* One annotated frame: the views' masks with the shown records drawn in,
 * carrying a meta for each emitted record. */
static GstFlowReturn
gst_mcvolume_push_annotation (GstMcVolume * self, const std::vector < mcv::View > &views,
    const std::vector < std::string > &names,
    const std::vector < mcv::MeasurementRecord > &shown,
    const std::vector < mcv::MeasurementRecord > &emitted, GstClockTime pts,
    GstClockTime duration, gboolean post)
{
  GstAggregator *agg = GST_AGGREGATOR (self);
  const GstVideoInfo *info = &self->state->out_info;

  for (const mcv::MeasurementRecord & r : emitted)
    if (post)
      gst_mcvolume_post_record (self, r);
  GstBuffer *out = gst_buffer_new_allocate (NULL, info->size, NULL);
  GstVideoFrame frame;
  if (!gst_video_frame_map (&frame, info, out, GST_MAP_WRITE)) {
    gst_buffer_unref (out);
    GST_ELEMENT_ERROR (self, STREAM, FAILED, ("Cannot map the annotation frame"), (NULL));
    return GST_FLOW_ERROR;
  }
  cv::Mat canvas (info->height, info->width, CV_8UC4, GST_VIDEO_FRAME_PLANE_DATA (&frame, 0),
      GST_VIDEO_FRAME_PLANE_STRIDE (&frame, 0));
  mcv::RenderAnnotation (views, names, shown, canvas);
  gst_video_frame_unmap (&frame);
  for (const mcv::MeasurementRecord & r : emitted) {
    mcv_record_to_meta (r, gst_buffer_add_mcvolume_meta (out));
    mcv_record_add_custom_meta (r, out);
  }
  GST_BUFFER_PTS (out) = pts;
  GST_BUFFER_DURATION (out) = duration;
  advance_position (agg, pts, duration);
  self->state->records += emitted.size ();
  return gst_aggregator_finish_buffer (agg, out);
}

/* Pushes records in order, and a GAP event for a set without one. */
static GstFlowReturn
gst_mcvolume_push_records (GstMcVolume * self,
    const std::vector < mcv::MeasurementRecord > &records, GstClockTime set_rt,
    GstClockTime duration, gboolean post, gboolean gap_buffers)
{
  GstAggregator *agg = GST_AGGREGATOR (self);
  GstSegment *seg = &GST_AGGREGATOR_PAD (agg->srcpad)->segment;
  GstFlowReturn ret = GST_FLOW_OK;

  if (!gst_mcvolume_ensure_caps (self))
    return GST_FLOW_NOT_NEGOTIATED;
  if (self->state->video_out) {
    /* Only at end of stream: the last objects' records on a frame of their own. */
    if (records.empty ())
      return GST_FLOW_OK;
    GstClockTime pts = GST_CLOCK_TIME_IS_VALID (seg->position) ? seg->position : 0;
    return gst_mcvolume_push_annotation (self, {}, {}, records, records, pts, duration, post);
  }
  for (const mcv::MeasurementRecord & r : records) {
    /* A buffer is stamped with the set it is emitted at (a per-object
     * record: the set where its object was found gone; at end of stream,
     * the end of the last set), so the text stream's times never go back;
     * the record's own pts and running-time fields name its set. */
    GstClockTime pts = GST_CLOCK_TIME_IS_VALID (set_rt) ?
        gst_segment_position_from_running_time (seg, GST_FORMAT_TIME, set_rt) :
        GST_CLOCK_TIME_NONE;
    if (!GST_CLOCK_TIME_IS_VALID (set_rt) && GST_CLOCK_TIME_IS_VALID (seg->position))
      pts = seg->position;
    else if (!GST_CLOCK_TIME_IS_VALID (pts) && r.running_time_ns >= 0)
      pts = gst_segment_position_from_running_time (seg, GST_FORMAT_TIME,
          (GstClockTime) r.running_time_ns);
    ret = gst_mcvolume_push_record (self, r, pts, duration, post);
    if (ret != GST_FLOW_OK)
      break;
  }
  /* Keep the output position moving with the sets even when a set gave no
   * record (per-object trigger, empty belt), so live timeouts advance; and
   * say so downstream with a GAP event, so that a muxer interleaving the
   * record stream with the cameras' (matroskamux) need not wait for it. */
  if (GST_CLOCK_TIME_IS_VALID (set_rt)) {
    GstClockTime start = gst_segment_position_from_running_time (seg, GST_FORMAT_TIME, set_rt);
    if (GST_CLOCK_TIME_IS_VALID (start)) {
      GstClockTime pos = start + (GST_CLOCK_TIME_IS_VALID (duration) ? duration : 0);
      const bool forward = !GST_CLOCK_TIME_IS_VALID (seg->position) || start >= seg->position;
      if (records.empty () && ret == GST_FLOW_OK && forward && gap_buffers) {
        GstBuffer *gap = gst_buffer_new ();
        GST_BUFFER_PTS (gap) = start;
        GST_BUFFER_DURATION (gap) = duration;
        GST_BUFFER_FLAG_SET (gap, GST_BUFFER_FLAG_GAP);
        GST_BUFFER_FLAG_SET (gap, GST_BUFFER_FLAG_DROPPABLE);
        ret = gst_aggregator_finish_buffer (agg, gap);
      } else if (records.empty () && ret == GST_FLOW_OK && forward) {
        /* The stream-start, caps and segment events go first: an empty
         * buffer list makes the base class send whichever are pending. */
        ret = gst_aggregator_finish_buffer_list (agg, gst_buffer_list_new ());
        if (ret == GST_FLOW_OK)
          gst_pad_push_event (GST_AGGREGATOR_SRC_PAD (agg), gst_event_new_gap (start,
                  GST_CLOCK_TIME_IS_VALID (duration) ? duration : GST_CLOCK_TIME_NONE));
      }
      if (!GST_CLOCK_TIME_IS_VALID (seg->position) || pos > seg->position)
        seg->position = pos;
    }
  }
  return ret;
}

/* Signed time of a head against the set, for messages. */
static gdouble
offset_seconds (GstClockTime rt, GstClockTime set_time)
{
  return ((gdouble) rt - (gdouble) set_time) / GST_SECOND;
}


static void
note_out_of_step (GstMcVolume * self, size_t slot, GstClockTime rt, GstClockTime set_time,
    bool ahead)
{
  State *st = self->state;
  PadCounters & c = st->counters[slot];
  c.out_of_step++;
  if (c.out_of_step < MCV_OUT_OF_STEP_SETS || c.warned)
    return;
  c.warned = true;
  const gchar *name = GST_OBJECT_NAME (st->pads[slot]);
  const gdouble off = offset_seconds (rt, set_time);
  if (ahead)
    GST_ELEMENT_WARNING (self, STREAM, FAILED,
        ("Pad %s is out of step: its frames are %.3f s ahead of the other cameras'; "
            "measuring from the cameras that agree", name, off),
        ("running time %" GST_TIME_FORMAT " on %s, the other cameras' set at %"
            GST_TIME_FORMAT "; its frames are kept until the others reach them",
            GST_TIME_ARGS (rt), name, GST_TIME_ARGS (set_time)));
  else
    GST_ELEMENT_WARNING (self, STREAM, FAILED,
        ("Pad %s is out of step: its frames are %.3f s behind the other cameras' and are "
            "dropped; measuring from the cameras that agree", name, -off),
        ("running time %" GST_TIME_FORMAT " on %s, the other cameras' set at %"
            GST_TIME_FORMAT, GST_TIME_ARGS (rt), name, GST_TIME_ARGS (set_time)));
}

static void
note_in_step (GstMcVolume * self, size_t slot)
{
  PadCounters & c = self->state->counters[slot];
  if (c.warned)
    GST_ELEMENT_INFO (self, STREAM, FAILED,
        ("Pad %s is in step with the other cameras again", GST_OBJECT_NAME (self->state->pads[slot])),
        (NULL));
  c.out_of_step = 0;
  c.warned = false;
}

/* The properties that size the work of one measurement, for messages. */
static std::string
work_properties (const Settings & s)
{
  gchar *text;
  switch (s.method) {
    case GST_MCVOLUME_METHOD_CARVING:
      text = g_strdup_printf ("method=carving voxels=%" G_GUINT64_FORMAT, s.voxels);
      break;
    case GST_MCVOLUME_METHOD_STRATIFIED:
      text = g_strdup_printf ("method=stratified cells=%" G_GUINT64_FORMAT " points=%"
          G_GUINT64_FORMAT, s.cells, s.points);
      break;
    default:
      text = s.target_rel_error > 0 ?
          g_strdup_printf ("points=%" G_GUINT64_FORMAT " max-points=%" G_GUINT64_FORMAT,
          s.points, s.max_points) : g_strdup_printf ("points=%" G_GUINT64_FORMAT, s.points);
      break;
  }
  std::string out = text;
  g_free (text);
  if (s.soft_masks)
    out += " soft-masks=true subpixel=" + std::to_string (s.subpixel);
  if (s.trigger == GST_MCVOLUME_TRIGGER_PER_OBJECT && s.combine == GST_MCVOLUME_COMBINE_PASSAGE)
    out += " combine=passage max-passage-views=" + std::to_string (s.max_passage_views);
  return out;
}

/* --------------------------------------------------------------- the set */

static mcv::FrameSetParams
frame_set_params (const Settings & s)
{
  mcv::FrameSetParams p;
  p.trigger = (mcv::TriggerKind) s.trigger;
  p.seed = s.seed;
  p.min_views = s.min_views;
  p.separate.min_area_px = (int) s.min_object_area;
  p.separate.margin_px = (int) s.border_margin;
  mcv::MeasureParams & mp = p.measure;
  mp.estimator.points = s.points;
  mp.estimator.sampler = (mcv::SamplerKind) s.sampler;
  mp.estimator.adjustment = s.adjustment;
  mp.bounds = (mcv::BoundsKind) s.bounds;
  mp.density_g_cm3 = s.density;
  mp.method = (mcv::MethodKind) s.method;
  mp.voxels = s.voxels;
  mp.cells = s.cells;
  mp.soft_masks = s.soft_masks;
  mp.subpixel = (int) s.subpixel;
  mp.target_rel_error = s.target_rel_error;
  mp.max_points = std::max (s.max_points, s.points);
  mp.check_consistency = s.check_views;
  return p;
}

/* The newest frame of every pad that has one. */
static std::vector<Head>
collect_heads (State * st, bool *all_eos)
{
  std::vector<Head> heads;
  *all_eos = true;
  for (size_t slot = 0; slot < st->pads.size (); ++slot) {
    GstMcVolumePad *pad = st->pads[slot];
    GstAggregatorPad *ap = GST_AGGREGATOR_PAD (pad);
    GstBuffer *buf = gst_aggregator_pad_peek_buffer (ap);
    if (!buf) {
      if (!gst_aggregator_pad_is_eos (ap))
        *all_eos = false;
      continue;
    }
    *all_eos = false;
    GstClockTime pts = GST_BUFFER_PTS (buf);
    GST_OBJECT_LOCK (pad);
    GstClockTime rt = gst_segment_to_running_time (&ap->segment, GST_FORMAT_TIME, pts);
    GST_OBJECT_UNLOCK (pad);
    /* A GAP event (queued by the base class as an empty buffer flagged
     * GAP) or an empty buffer: this camera has no frame for the set. */
    const bool gap = GST_BUFFER_FLAG_IS_SET (buf, GST_BUFFER_FLAG_GAP) ||
        gst_buffer_get_size (buf) == 0;
    heads.push_back ({pad, buf, rt, pts, slot, gap});
  }
  return heads;
}

/* Which heads form the set (lib's MatchFrames), the tolerance being half
 * the shortest frame unless sync-tolerance is set. */
static std::vector<mcv::FrameFate>
place_heads (const std::vector<Head> & heads, const Settings & s, GstClockTime * set_time)
{
  GstClockTime min_duration = GST_CLOCK_TIME_NONE;
  for (const Head & h : heads) {
    GstClockTime d = frame_duration (h.pad->state, h.buffer);
    if (GST_CLOCK_TIME_IS_VALID (d) && !h.gap)
      min_duration = GST_CLOCK_TIME_IS_VALID (min_duration) ? std::min (min_duration, d) : d;
  }
  GstClockTime tolerance = s.sync_tolerance;
  if (tolerance == 0)
    tolerance = GST_CLOCK_TIME_IS_VALID (min_duration) ? min_duration / 2 : GST_SECOND / 60;
  static_assert (mcv::kNoTimeNs == GST_CLOCK_TIME_NONE, "no time");
  std::vector<uint64_t> times;
  for (const Head & h : heads)
    times.push_back (h.running_time);
  return mcv::MatchFrames (times, tolerance, set_time);
}

/* Drops the heads older than the set. TRUE when the set waits for those
 * pads' next frames (a camera one frame behind catches up), unless the pad
 * has been out of step for a while. */
static bool
drop_stale (GstMcVolume * self, const std::vector<Head> & heads,
    const std::vector<mcv::FrameFate> & fate, GstClockTime set_time)
{
  State *st = self->state;
  bool wait = false;
  for (size_t i = 0; i < heads.size (); ++i) {
    if (fate[i] != mcv::FrameFate::kStale)
      continue;
    const Head & h = heads[i];
    GST_LOG_OBJECT (h.pad, "dropping frame at %" GST_TIME_FORMAT
        ", older than the set at %" GST_TIME_FORMAT, GST_TIME_ARGS (h.running_time),
        GST_TIME_ARGS (set_time));
    gst_aggregator_pad_drop_buffer (GST_AGGREGATOR_PAD (h.pad));
    st->dropped++;
    st->counters[h.slot].dropped++;
    note_out_of_step (self, h.slot, h.running_time, set_time, false);
    if (st->counters[h.slot].out_of_step < MCV_OUT_OF_STEP_SETS)
      wait = true;
  }
  return wait;
}

/* The set's views: the mapped masks of its heads, in pad order. */
struct SetViews
{
  std::vector<mcv::View> views;
  std::vector<std::string> names;
  std::vector<size_t> slots;            /* each view's pad */
  std::vector<GstVideoFrame> frames;    /* one per head */
  std::vector<bool> mapped;
  gint top = -1;                        /* index of the top view in views */
  mcv::SetStamp stamp;
};

/* Seconds from the NTP epoch (1900) to the Unix epoch (1970). */
#define MCV_NTP_UNIX_OFFSET_S G_GUINT64_CONSTANT (2208988800)

/* The set's capture time in microseconds since the Unix epoch (the
 * record's `utc`, docs/RECORD.md): the reference timestamp of its first
 * frame (timestamp/x-unix or timestamp/x-ntp) when the source gave one;
 * else its running time mapped to the real time by the relation taken at
 * the first set after start: the element's clock's time against the real
 * time when it has a clock then (base time + running time on that clock),
 * or, a set measured while prerolling before the pipeline has a clock, the
 * set's running time against the real time it is measured at; else, with
 * no running time, the real time now. */
static gint64
set_utc_us (GstMcVolume * self, GstBuffer * frame, GstClockTime set_time)
{
  if (frame) {
    gpointer iter = NULL;
    GstMeta *meta;
    while ((meta = gst_buffer_iterate_meta_filtered (frame, &iter,
                GST_REFERENCE_TIMESTAMP_META_API_TYPE))) {
      const GstReferenceTimestampMeta *ref = (const GstReferenceTimestampMeta *) meta;
      if (!ref->reference || gst_caps_is_empty (ref->reference) ||
          !GST_CLOCK_TIME_IS_VALID (ref->timestamp))
        continue;
      const GstStructure *s = gst_caps_get_structure (ref->reference, 0);
      if (gst_structure_has_name (s, "timestamp/x-unix"))
        return (gint64) (ref->timestamp / 1000);
      if (gst_structure_has_name (s, "timestamp/x-ntp") &&
          ref->timestamp >= MCV_NTP_UNIX_OFFSET_S * GST_SECOND)
        return (gint64) ((ref->timestamp - MCV_NTP_UNIX_OFFSET_S * GST_SECOND) / 1000);
    }
  }
  if (!GST_CLOCK_TIME_IS_VALID (set_time))
    return g_get_real_time ();
  State *st = self->state;
  GstClock *clock = gst_element_get_clock (GST_ELEMENT (self));
  if (!st->utc_anchored || (st->utc_by_clock && clock && clock != st->utc_clock.get ())) {
    st->utc_anchored = true;
    st->utc_by_clock = clock != NULL;
    st->utc_real_at_us = g_get_real_time ();
    if (clock) {
      st->utc_clock_at = gst_clock_get_time (clock);
      st->utc_clock.reset (GST_CLOCK (gst_object_ref (clock)),
          [](GstClock * c) { gst_object_unref (c); });
    } else {
      st->utc_clock_at = set_time;
    }
    GST_DEBUG_OBJECT (self, "utc: running time mapped to the real time by %s",
        clock ? "the clock" : "the first set's running time");
  }
  gint64 since_ns;              /* from the relation's instant to the set */
  if (!st->utc_by_clock) {
    since_ns = (gint64) set_time - (gint64) st->utc_clock_at;
  } else if (clock) {
    const GstClockTime base = gst_element_get_base_time (GST_ELEMENT (self));
    since_ns = (gint64) (base + set_time) - (gint64) st->utc_clock_at;
  } else {
    return g_get_real_time ();
  }
  if (clock)
    gst_object_unref (clock);
  return st->utc_real_at_us + since_ns / 1000;
}

/* Notes each pad's place in the set (out of step, a gap, ended) and maps
 * the masks of the heads in it. */
static GstFlowReturn
map_views (GstMcVolume * self, const std::vector<Head> & heads,
    const std::vector<mcv::FrameFate> & fate, GstClockTime set_time, SetViews * sv)
{
  State *st = self->state;
  const Head *anchor = NULL;
  for (size_t slot = 0; slot < st->pads.size (); ++slot) {
    GstMcVolumePad *pad = st->pads[slot];
    size_t i = 0;
    while (i < heads.size () && heads[i].pad != pad)
      i++;
    const bool present = i < heads.size ();
    const bool in_set = present && fate[i] == mcv::FrameFate::kInSet;
    if (present && fate[i] == mcv::FrameFate::kAhead)
      note_out_of_step (self, slot, heads[i].running_time, set_time, true);
    else if (in_set)
      note_in_step (self, slot);
    if (in_set && !heads[i].gap) {
      if (!anchor)
        anchor = &heads[i];
      continue;
    }
    sv->stamp.missing.push_back (GST_OBJECT_NAME (pad));
    if (in_set && heads[i].gap)
      st->counters[slot].gaps++;
    /* A camera that ended (unplugged, or its file done) while others still
     * deliver frames: say so once, and keep measuring from the rest. */
    if (!present && gst_aggregator_pad_is_eos (GST_AGGREGATOR_PAD (pad)) &&
        std::find (st->ended.begin (), st->ended.end (), pad) == st->ended.end ()) {
      st->ended.push_back (pad);
      GST_ELEMENT_WARNING (self, STREAM, FAILED,
          ("Pad %s ended; measuring from the other views", GST_OBJECT_NAME (pad)),
          ("end of stream on %s while other pads still deliver frames",
              GST_OBJECT_NAME (pad)));
    }
  }
  if (!anchor) {
    /* Only gaps in this set. */
    for (const Head & h : heads)
      if (h.gap)
        anchor = &h;
  }
  sv->stamp.pts_ns = anchor && GST_CLOCK_TIME_IS_VALID (anchor->pts) ? (gint64) anchor->pts : -1;
  sv->stamp.running_time_ns = GST_CLOCK_TIME_IS_VALID (set_time) ? (gint64) set_time : -1;
  sv->stamp.utc = mcv::FormatUtc (set_utc_us (self, anchor ? anchor->buffer : NULL, set_time));

  sv->frames.resize (heads.size ());
  sv->mapped.assign (heads.size (), false);
  for (size_t i = 0; i < heads.size (); ++i) {
    if (fate[i] != mcv::FrameFate::kInSet || heads[i].gap)
      continue;
    PadState *ps = heads[i].pad->state;
    if (!ps->have_info || !ps->have_camera) {
      GST_ELEMENT_ERROR (self, CORE, NEGOTIATION,
          ("Pad %s: data before caps", GST_OBJECT_NAME (heads[i].pad)), (NULL));
      return GST_FLOW_NOT_NEGOTIATED;
    }
    if (!gst_video_frame_map (&sv->frames[i], &ps->info, heads[i].buffer, GST_MAP_READ)) {
      GST_ELEMENT_ERROR (self, STREAM, FAILED,
          ("Pad %s: a mask buffer of %" G_GSIZE_FORMAT " bytes is too small for its %dx%d "
              "caps", GST_OBJECT_NAME (heads[i].pad), gst_buffer_get_size (heads[i].buffer),
              ps->info.width, ps->info.height), (NULL));
      return GST_FLOW_ERROR;
    }
    sv->mapped[i] = true;
    if ((gint) heads[i].slot == st->top_slot)
      sv->top = (gint) sv->views.size ();
    mcv::View view;
    view.camera = ps->camera;
    view.mask = cv::Mat (ps->info.height, ps->info.width, CV_8UC1,
        GST_VIDEO_FRAME_PLANE_DATA (&sv->frames[i], 0),
        GST_VIDEO_FRAME_PLANE_STRIDE (&sv->frames[i], 0));
    sv->views.push_back (view);
    sv->names.push_back (GST_OBJECT_NAME (heads[i].pad));
    sv->slots.push_back (heads[i].slot);
  }
  return GST_FLOW_OK;
}

/* Measures the set (lib). A flush or a stop gives it up (`*cancelled`);
 * any other exception is an element error naming the properties that size
 * the work. */
static GstFlowReturn
measure_views (GstMcVolume * self, const Settings & s, SetViews & sv,
    mcv::FrameSetResult * result, bool *measured, bool *cancelled)
{
  State *st = self->state;
  mcv::FrameSetParams p = frame_set_params (s);
  p.measure.estimator.cancel = self->cancel;
  p.identity.lane = s.lane_id;
  p.identity.software = VERSION;
  GST_OBJECT_LOCK (self);
  p.identity.calibration = self->stats->calibration;
  GST_OBJECT_UNLOCK (self);
  try {
    *result = st->measurer->Measure (sv.views, sv.names, sv.top, sv.stamp, p);
  } catch (const mcv::Cancelled &) {
    /* The set is given up, not measured, and its frames are left to the
     * flush (a flush of one pad alone leaves the others' frames for the
     * next set). The base class ends the loop. */
    st->cancelled++;
    *cancelled = true;
    return GST_FLOW_OK;
  } catch (const std::bad_alloc &) {
    GST_ELEMENT_ERROR (self, RESOURCE, NO_SPACE_LEFT,
        ("Out of memory measuring set %" G_GUINT64_FORMAT " with %s", st->measurer->sets (),
            work_properties (s).c_str ()),
        ("lower the property named, or give the process more memory"));
    return GST_FLOW_ERROR;
  } catch (const std::exception & e) {
    GST_ELEMENT_ERROR (self, STREAM, FAILED,
        ("Cannot measure set %" G_GUINT64_FORMAT " (%s)", st->measurer->sets (),
            work_properties (s).c_str ()), ("%s", e.what ()));
    return GST_FLOW_ERROR;
  }
  if (result->skipped == mcv::SetSkip::kNone) {
    *measured = true;
    /* combine=passage: a passage measurement was stopped after the set was
     * taken; its object's record waits for the next set or the end. */
    if (result->deferred)
      st->cancelled++;
    if (result->track_jump_mm > 0 && !st->warned_gate) {
      st->warned_gate = true;
      GST_ELEMENT_WARNING (self, STREAM, FAILED,
          ("trigger=per-object: objects moved about %.0f mm between two sets, more than "
              "track-gate (%.0f mm), so they are reported more than once; set track-gate "
              "to at least %.0f", result->track_jump_mm, s.track_gate,
              std::ceil (1.5 * result->track_jump_mm)),
          ("the belt moves further per frame set than the tracker's gate allows"));
    }
    for (size_t slot : sv.slots)
      st->counters[slot].frames++;
    for (size_t slot = 0; slot < st->pads.size (); ++slot)
      if (std::find (sv.slots.begin (), sv.slots.end (), slot) == sv.slots.end ())
        st->counters[slot].missing++;
    return GST_FLOW_OK;
  }
  st->skipped++;
  if (result->skipped == mcv::SetSkip::kNoTopView && !st->warned_no_top) {
    st->warned_no_top = true;
    GST_ELEMENT_WARNING (self, STREAM, FAILED,
        ("trigger=per-object: a set without the top view (%s) cannot follow objects; "
            "such sets are not measured", st->top_slot >= 0 ?
            GST_OBJECT_NAME (st->pads[st->top_slot]) : "unknown"),
        ("objects already followed are reported when they leave or at end of stream"));
  } else if (result->skipped == mcv::SetSkip::kTooFewViews) {
    GST_DEBUG_OBJECT (self, "skipping a set of %u views (min-views %u)",
        (guint) sv.views.size (), s.min_views);
  }
  return GST_FLOW_OK;
}

/* End of stream: objects still in view are measured from the sets they
 * had, and reported now. */
static GstFlowReturn
finish_stream (GstMcVolume * self, const Settings & s)
{
  State *st = self->state;
  std::vector<mcv::MeasurementRecord> last;
  try {
    last = st->measurer->Finish ();
  } catch (const mcv::Cancelled &) {
    /* A passage measurement stopped by a flush: the objects wait for the
     * stream that follows it. */
    st->cancelled++;
    gst_mcvolume_publish_stats (self);
    return GST_FLOW_FLUSHING;
  } catch (const std::bad_alloc &) {
    GST_ELEMENT_ERROR (self, RESOURCE, NO_SPACE_LEFT,
        ("Out of memory measuring the objects still in view at end of stream with %s",
            work_properties (s).c_str ()),
        ("lower the property named or max-passage-views, or give the process more memory"));
    return GST_FLOW_ERROR;
  } catch (const std::exception & e) {
    GST_ELEMENT_ERROR (self, STREAM, FAILED,
        ("Cannot measure the objects still in view at end of stream (%s)",
            work_properties (s).c_str ()), ("%s", e.what ()));
    return GST_FLOW_ERROR;
  }
  if (!last.empty ()) {
    GstFlowReturn ret = gst_mcvolume_push_records (self, last, GST_CLOCK_TIME_NONE,
        st->last_duration, s.post_messages, s.gap_buffers);
    gst_mcvolume_publish_stats (self);
    if (ret != GST_FLOW_OK)
      return ret;
  }
  return GST_FLOW_EOS;
}

/* The duration of the set: its first frame's. */
static GstClockTime
set_duration (const std::vector<Head> & heads, const std::vector<mcv::FrameFate> & fate)
{
  for (size_t i = 0; i < heads.size (); ++i) {
    GstClockTime d = frame_duration (heads[i].pad->state, heads[i].buffer);
    if (fate[i] == mcv::FrameFate::kInSet && GST_CLOCK_TIME_IS_VALID (d))
      return d;
  }
  return GST_CLOCK_TIME_NONE;
}

/* The operator's picture of the set, drawn while its masks are mapped. */
static GstFlowReturn
push_picture (GstMcVolume * self, const Settings & s, const SetViews & sv,
    const mcv::FrameSetResult & result, GstClockTime set_time, GstClockTime duration)
{
  GstSegment *seg = &GST_AGGREGATOR_PAD (GST_AGGREGATOR (self)->srcpad)->segment;
  GstClockTime pts = GST_CLOCK_TIME_IS_VALID (set_time) ?
      gst_segment_position_from_running_time (seg, GST_FORMAT_TIME, set_time) :
      GST_CLOCK_TIME_NONE;
  return gst_mcvolume_push_annotation (self, sv.views, sv.names, result.shown, result.records,
      pts, duration, s.post_messages);
}

/* Unmaps the set's masks and releases the heads; the buffers of the set
 * are dropped from their pads unless it was given up. Heads that wait for
 * a later set stay queued. */
static void
release_set (const std::vector<Head> & heads, const std::vector<mcv::FrameFate> & fate,
    SetViews & sv, bool keep_set)
{
  for (size_t i = 0; i < sv.mapped.size (); ++i)
    if (sv.mapped[i])
      gst_video_frame_unmap (&sv.frames[i]);
  for (size_t i = 0; i < heads.size (); ++i) {
    gst_buffer_unref (heads[i].buffer);
    if (fate[i] == mcv::FrameFate::kInSet && !keep_set)
      gst_aggregator_pad_drop_buffer (GST_AGGREGATOR_PAD (heads[i].pad));
  }
}

GstFlowReturn
gst_mcvolume_aggregate (GstAggregator * agg, gboolean timeout)
{
  GstMcVolume *self = GST_MCVOLUME (agg);
  State *st = self->state;

  GST_OBJECT_LOCK (self);
  const Settings s = *self->settings;
  GST_OBJECT_UNLOCK (self);

  bool all_eos;
  std::vector<Head> heads = collect_heads (st, &all_eos);
  if (heads.empty ())
    return all_eos ? finish_stream (self, s) : GST_FLOW_OK;

  GstClockTime set_time;
  const std::vector<mcv::FrameFate> fate = place_heads (heads, s, &set_time);
  SetViews sv;
  if (drop_stale (self, heads, fate, set_time)) {
    release_set (heads, fate, sv, true);
    gst_mcvolume_publish_stats (self);
    return GST_FLOW_OK;         /* called again when the next frames are queued */
  }

  GstFlowReturn ret = map_views (self, heads, fate, set_time, &sv);
  mcv::FrameSetResult result;
  bool measured = false, cancelled = false, pushed = false;
  if (ret == GST_FLOW_OK)
    ret = measure_views (self, s, sv, &result, &measured, &cancelled);
  const GstClockTime duration = set_duration (heads, fate);
  if (ret == GST_FLOW_OK && measured) {
    if (!gst_mcvolume_ensure_caps (self)) {
      ret = GST_FLOW_NOT_NEGOTIATED;
    } else if (st->video_out) {
      ret = push_picture (self, s, sv, result, set_time, duration);
      pushed = true;
    }
  }
  release_set (heads, fate, sv, cancelled);
  st->last_duration = duration;
  if (ret != GST_FLOW_OK || cancelled) {
    gst_mcvolume_publish_stats (self);
    return ret;
  }

  if (timeout && !sv.stamp.missing.empty ())
    GST_DEBUG_OBJECT (self, "measured a set without %u late views",
        (guint) sv.stamp.missing.size ());
  if (!pushed)
    ret = gst_mcvolume_push_records (self, result.records, set_time, duration,
        s.post_messages, s.gap_buffers);
  GST_OBJECT_LOCK (self);
  self->stats->last_running_time = set_time;
  GST_OBJECT_UNLOCK (self);
  gst_mcvolume_publish_stats (self);
  return ret;
}

