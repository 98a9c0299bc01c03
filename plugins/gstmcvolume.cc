// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
/* gst-mcvolume
 *
 * mcvolume: matches one silhouette per camera by running time and measures
 * the object's volume by the Monte Carlo method.
 *
 * This file is the element's GObject side: its documentation, its
 * properties (29, each with its documentation block, which is most of the
 * length), its request pads frozen at start, the calibration loaded, and
 * negotiation. The streaming side is gstmcvolumeset.cc, the sink pad
 * gstmcvolumepad.cc, the record's conversions gstmcvrecord.cc, the enum
 * types gstmcvolumeenums.cc.
 */

/**
 * SECTION:element-mcvolume
 * @title: mcvolume
 *
 * A synchronizing aggregator with one request pad (`sink_%u`) per camera.
 * Each pad takes GRAY8 silhouette masks (from `silhouettesegment`) and the
 * camera's calibration, as a file (`sink_N::calibration=cam0.yml`), inline
 * matrices, or a rig file on the element (`rig=rig.yml`: `camera_N` goes to
 * `sink_N`). For every matched set of frames the element builds a bounding
 * box from the silhouettes, draws points in it, projects each into every
 * mask, and reports
 *
 *   volume = box volume x fraction inside all masks x adjustment
 *
 * with its standard error, three ways: an element message named `mcvolume`
 * on the bus, a #GstMcVolumeMeta on the output buffer, and the output stream
 * itself (`text/x-raw, format=utf8`, one JSON object per line).
 *
 * ## The message and the record
 *
 * The `mcvolume` element message, the meta and each JSON line carry:
 *
 * - `volume` (double, cm^3): adjustment applied
 * - `stderr` (double, cm^3): the estimator's standard error
 * - `raw-volume` (double, cm^3): before the adjustment
 * - `adjustment` (double)
 * - `points` (guint64), `hits` (guint64), `hit-fraction` (double)
 * - `box` (GstValueArray of 6 doubles, mm): x_l, x_u, y_l, y_u, z_l, z_u
 * - `box-volume` (double, cm^3)
 * - `views` (guint): views in the set
 * - `complete` (gboolean): every pad gave a silhouette, none empty or cut by
 *   the image border
 * - `object-id` (gint64, -1 when none)
 * - `set` (guint64): index of the measured set
 * - `pts`, `running-time` (guint64, ns) of the set
 * - `mass` (double, g): only when `density` is set
 * - `missing` (GstValueArray of strings): pads without a frame in the set
 * - `incomplete-views` (GstValueArray of strings): pads whose silhouette is
 *   empty or cut
 * - `shared-views` (GstValueArray of strings): with several objects in view, pads where
 *   this object's silhouette merges with a neighbour's (the volume is then
 *   an upper bound)
 * - `inconsistent-views` (GstValueArray of strings): pads whose silhouette the other
 *   views and the calibration cannot explain (swapped or moved cameras,
 *   frames of another rig); the record is then not complete
 * - `sets` (guint64 array), `spread` (double, cm^3): trigger=per-object
 * - `views-used` (guint), `alignment-residual` (double, mm), `set-volume`
 *   (double, cm^3, the sets' median): combine=passage records
 * - `sampler`, `bounds` (strings; `sampler` ends in `-stratified` with
 *   method=stratified, whose points and hits are the undecided cells');
 *   `note` (string) when no volume could be
 *   computed
 * - `id` (string): unique across restarts and lanes,
 *   `<lane>/<utc>/<set>/<n>`
 * - `utc` (string): the set's capture time, ISO 8601 UTC with microseconds:
 *   the frame's #GstReferenceTimestampMeta (timestamp/x-unix or
 *   timestamp/x-ntp) when the source gives one, else the set's running time
 *   on the pipeline clock mapped to the real-time clock
 * - `lane` (string): `lane-id`; `software` (string): the version;
 *   `seed` (guint64): `seed`; `calibration` (string): `calibration-hash`
 *
 * ## The mcvolume-stats message
 *
 * With `stats-interval` above 0, while PLAYING, the element posts an
 * element message named `mcvolume-stats` every `stats-interval`
 * nanoseconds of the pipeline clock (a #GstClock periodic id, so it comes
 * also when no frame does). Its structure is the `stats` property's:
 *
 * - `sets`, `skipped`, `dropped`, `records`, `cancelled`, `objects`
 *   (guint64): as in `stats`
 * - `last-running-time` (guint64, ns): the running time of the last set
 * - `pads` (GstValueArray of `pad` structures): per pad `name`, `frames`,
 *   `dropped`, `gaps`, `missing`, `out-of-step`
 * - `running-time` (guint64, ns): the running time the message was taken at
 *
 * ## Faults
 *
 * A GAP event or an empty buffer on a pad is that camera missing from the
 * set (named in `missing`). A camera whose timestamps fall outside the other
 * cameras' sets (its clock ahead or behind) is left out of their sets, with
 * one warning naming the pad and the offset per episode. A flush or going to
 * READY stops a measurement under way. The `stats` property counts sets
 * measured and skipped, records, and per pad frames, drops and gaps.
 *
 * ## Example launch line
 * |[
 * gst-launch-1.0 mcvolume name=m rig=calibration/rig/default-rig.yml ! fdsink \
 *   mcvscenesrc camera=0 num-buffers=1 ! silhouettesegment ! m.sink_0 \
 *   mcvscenesrc camera=1 num-buffers=1 ! silhouettesegment ! m.sink_1 \
 *   mcvscenesrc camera=2 num-buffers=1 ! silhouettesegment ! m.sink_2 \
 *   mcvscenesrc camera=3 num-buffers=1 ! silhouettesegment ! m.sink_3 \
 *   mcvscenesrc camera=4 num-buffers=1 ! silhouettesegment ! m.sink_4
 * ]| Measures the paper's ball from the five default cameras and prints one
 * JSON line.
 */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include "gstmcvolumeprivate.h"
#include "gstmcvprops.h"
#include "gstmcvrecord.h"
#include "gstmcvutil.h"

#include "calib/fingerprint.h"
#include "core/bounds.h"
#include "core/calibration.h"

#include <algorithm>
#include <string>
#include <vector>

GST_DEBUG_CATEGORY (gst_mcvolume_debug);
#define GST_CAT_DEFAULT gst_mcvolume_debug

#define MCV_MASK_CAPS "video/x-raw, format = (string) GRAY8, " \
  "width = " GST_VIDEO_SIZE_RANGE ", height = " GST_VIDEO_SIZE_RANGE ", " \
  "framerate = " GST_VIDEO_FPS_RANGE
#define MCV_RECORD_CAPS "text/x-raw, format = (string) utf8"
/* The operator's view, negotiated when downstream asks for video. */
#define MCV_ANNOTATION_CAPS "video/x-raw, format = (string) BGRx, " \
  "width = (int) [ 96, 8192 ], height = (int) [ 64, 8192 ], framerate = " GST_VIDEO_FPS_RANGE
#define MCV_ANNOTATION_WIDTH 960
#define MCV_ANNOTATION_HEIGHT 360

static GstStaticPadTemplate src_template = GST_STATIC_PAD_TEMPLATE ("src",
    GST_PAD_SRC, GST_PAD_ALWAYS, GST_STATIC_CAPS (MCV_RECORD_CAPS "; " MCV_ANNOTATION_CAPS));

/* ---------------------------------------------------------------- element */

/* Drops start()'s references to the pads: in stop(), when start() fails
 * (the base class then does not call stop()), and at finalize. */
static void
release_pads (State * st)
{
  for (GstMcVolumePad * p : st->pads)
    gst_object_unref (p);
  st->pads.clear ();
}



/* The most cells method=stratified may divide the box into: its
 * classification keeps about 34 bytes per cell (150 MB here). */
#define MCV_MAX_CELLS (1u << 22)

static void gst_mcvolume_child_proxy_init (gpointer g_iface, gpointer iface_data);

/* The properties stored in Settings (gstmcvprops.h); stats is read from
 * the counters instead. */
static McvPropertyTable<Settings> &
props (void)
{
  static McvPropertyTable<Settings> table;
  return table;
}

static guint prop_stats, prop_calibration_hash;

G_DEFINE_TYPE_WITH_CODE (GstMcVolume, gst_mcvolume, GST_TYPE_AGGREGATOR,
    G_IMPLEMENT_INTERFACE (GST_TYPE_CHILD_PROXY, gst_mcvolume_child_proxy_init);
    GST_DEBUG_CATEGORY_INIT (gst_mcvolume_debug, "mcvolume", 0,
        "Monte Carlo volume measurement"));
GST_ELEMENT_REGISTER_DEFINE (mcvolume, "mcvolume", GST_RANK_NONE, GST_TYPE_MCVOLUME);

static void
gst_mcvolume_set_property (GObject * object, guint prop_id, const GValue * value,
    GParamSpec * pspec)
{
  props ().SetProperty (object, *GST_MCVOLUME (object)->settings, prop_id, value, pspec);
}

/* The stats property's structure (see its documentation). */
static GstStructure *
stats_structure (const Stats & st)
{
  GstStructure *out = gst_structure_new ("mcvolume-stats",
      "sets", G_TYPE_UINT64, st.sets,
      "skipped", G_TYPE_UINT64, st.skipped,
      "dropped", G_TYPE_UINT64, st.dropped,
      "records", G_TYPE_UINT64, st.records,
      "cancelled", G_TYPE_UINT64, st.cancelled,
      "objects", G_TYPE_UINT64, st.objects,
      "last-running-time", G_TYPE_UINT64, (guint64) st.last_running_time, NULL);
  GValue pads = G_VALUE_INIT;
  g_value_init (&pads, GST_TYPE_ARRAY);
  for (size_t i = 0; i < st.pads.size (); ++i) {
    const PadCounters & c = st.pads[i];
    GstStructure *pad = gst_structure_new ("pad",
        "name", G_TYPE_STRING, st.names[i].c_str (),
        "frames", G_TYPE_UINT64, c.frames,
        "dropped", G_TYPE_UINT64, c.dropped,
        "gaps", G_TYPE_UINT64, c.gaps,
        "missing", G_TYPE_UINT64, c.missing,
        "out-of-step", G_TYPE_BOOLEAN, (gboolean) (c.out_of_step > 0), NULL);
    GValue v = G_VALUE_INIT;
    g_value_init (&v, GST_TYPE_STRUCTURE);
    g_value_take_boxed (&v, pad);
    gst_value_array_append_and_take_value (&pads, &v);
  }
  gst_structure_take_value (out, "pads", &pads);
  return out;
}

static void
gst_mcvolume_get_property (GObject * object, guint prop_id, GValue * value,
    GParamSpec * pspec)
{
  GstMcVolume *self = GST_MCVOLUME (object);

  GST_OBJECT_LOCK (self);
  if (prop_id == prop_stats)
    g_value_take_boxed (value, stats_structure (*self->stats));
  else if (prop_id == prop_calibration_hash)
    g_value_set_string (value, self->stats->calibration.empty ()? NULL :
        self->stats->calibration.c_str ());
  else if (!props ().Get (*self->settings, prop_id, value))
    G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
  GST_OBJECT_UNLOCK (self);
}

static void
gst_mcvolume_finalize (GObject * object)
{
  GstMcVolume *self = GST_MCVOLUME (object);

  delete self->settings;
  release_pads (self->state);
  delete self->state;
  delete self->stats;
  delete self->cancel;
  if (self->stats_id)
    gst_clock_id_unref (self->stats_id);
  G_OBJECT_CLASS (gst_mcvolume_parent_class)->finalize (object);
}

/* ------------------------------------------------------------ child proxy */

static GObject *
gst_mcvolume_child_proxy_get_child_by_index (GstChildProxy * proxy, guint index)
{
  GstElement *element = GST_ELEMENT_CAST (proxy);
  GObject *obj = NULL;

  GST_OBJECT_LOCK (element);
  obj = (GObject *) g_list_nth_data (element->sinkpads, index);
  if (obj)
    gst_object_ref (obj);
  GST_OBJECT_UNLOCK (element);
  return obj;
}

static guint
gst_mcvolume_child_proxy_get_children_count (GstChildProxy * proxy)
{
  GstElement *element = GST_ELEMENT_CAST (proxy);
  guint count;

  GST_OBJECT_LOCK (element);
  count = element->numsinkpads;
  GST_OBJECT_UNLOCK (element);
  return count;
}

static void
gst_mcvolume_child_proxy_init (gpointer g_iface, gpointer)
{
  GstChildProxyInterface *iface = (GstChildProxyInterface *) g_iface;

  iface->get_child_by_index = gst_mcvolume_child_proxy_get_child_by_index;
  iface->get_children_count = gst_mcvolume_child_proxy_get_children_count;
}

static GstPad *
gst_mcvolume_request_new_pad (GstElement * element, GstPadTemplate * templ,
    const gchar * name, const GstCaps * caps)
{
  GstState state;

  GST_OBJECT_LOCK (element);
  state = GST_STATE (element);
  GST_OBJECT_UNLOCK (element);
  /* The pad set is frozen and validated in start(). */
  if (state >= GST_STATE_PAUSED) {
    GST_ELEMENT_WARNING (element, CORE, PAD,
        ("Cannot add a camera pad%s%s while running: request every sink_%%u pad before "
            "the pipeline goes to PAUSED", name ? " " : "", name ? name : ""),
        ("mcvolume's pad set is frozen and validated when it starts"));
    return NULL;
  }
  GstPad *pad = GST_ELEMENT_CLASS (gst_mcvolume_parent_class)->request_new_pad (element,
      templ, name, caps);
  if (pad)
    gst_child_proxy_child_added (GST_CHILD_PROXY (element), G_OBJECT (pad),
        GST_OBJECT_NAME (pad));
  return pad;
}

static void
gst_mcvolume_release_pad (GstElement * element, GstPad * pad)
{
  gst_child_proxy_child_removed (GST_CHILD_PROXY (element), G_OBJECT (pad),
      GST_OBJECT_NAME (pad));
  GST_ELEMENT_CLASS (gst_mcvolume_parent_class)->release_pad (element, pad);
}

/* ------------------------------------------------------------ calibration */

/* Resolves every pad's camera: its own file, its inline matrices (completed
 * by the image size from caps), or the rig's camera_N. */
static gboolean
gst_mcvolume_load_cameras (GstMcVolume * self, const Settings & s)
{
  std::vector<mcv::Camera> rig;
  if (!s.rig.empty ()) {
    try {
      rig = mcv::LoadRig (s.rig);
    } catch (const mcv::CalibrationError & e) {
      GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
          ("Cannot use rig file '%s'", s.rig.c_str ()), ("%s", e.what ()));
      return FALSE;
    }
  }
  for (GstMcVolumePad * pad : self->state->pads)
    if (!gst_mcvolume_pad_resolve_camera (pad, GST_ELEMENT (self), rig, s.rig))
      return FALSE;
  return TRUE;
}

/* -------------------------------------------------------------- lifecycle */

static gint
compare_pad_index (gconstpointer a, gconstpointer b)
{
  return gst_mcvolume_pad_index (GST_PAD (a)) - gst_mcvolume_pad_index (GST_PAD (b));
}

/* Copies the streaming state's counters for the stats property. */
void
gst_mcvolume_publish_stats (GstMcVolume * self)
{
  const State *st = self->state;
  GST_OBJECT_LOCK (self);
  Stats *out = self->stats;
  out->sets = st->measurer->sets ();
  out->skipped = st->skipped;
  out->dropped = st->dropped;
  out->records = st->records;
  out->cancelled = st->cancelled;
  out->objects = st->measurer->tracked ();
  out->pads = st->counters;
  out->names.clear ();
  for (GstMcVolumePad * p : st->pads)
    out->names.push_back (GST_OBJECT_NAME (p));
  GST_OBJECT_UNLOCK (self);
}

void
gst_mcvolume_update_calibration (GstMcVolume * self)
{
  std::vector<const mcv::Camera *> cameras;
  for (GstMcVolumePad * p : self->state->pads)
    cameras.push_back (p->state->have_camera ? &p->state->camera : nullptr);
  const std::string text = mcv::CanonicalCameras (cameras);
  gchar *hash = g_compute_checksum_for_string (G_CHECKSUM_SHA256, text.c_str (), -1);
  GST_OBJECT_LOCK (self);
  const bool changed = self->stats->calibration != hash;
  self->stats->calibration = hash;
  GST_OBJECT_UNLOCK (self);
  if (changed) {
    GST_INFO_OBJECT (self, "calibration %s of:\n%s", hash, text.c_str ());
    g_object_notify_by_pspec (G_OBJECT (self),
        g_object_class_find_property (G_OBJECT_GET_CLASS (self), "calibration-hash"));
  }
  g_free (hash);
}

/* The slot of the top camera among all pads: role=top, else the one looking
 * most downwards. The cameras' poses and roles are fixed from start() on
 * (an inline camera's size comes later, its pose does not). */
static gint
find_top_slot (const State * st)
{
  std::vector<mcv::View> cams (st->pads.size ());
  for (size_t i = 0; i < st->pads.size (); ++i) {
    GstMcVolumePad *pad = st->pads[i];
    if (gst_mcvolume_pad_is_top (pad))
      return (gint) i;
    cams[i].camera = pad->state->camera;
  }
  return mcv::FindTopView (cams);
}

static gboolean gst_mcvolume_start_checked (GstMcVolume * self);

static gboolean
gst_mcvolume_start (GstAggregator * agg)
{
  GstMcVolume *self = GST_MCVOLUME (agg);
  if (gst_mcvolume_start_checked (self))
    return TRUE;
  release_pads (self->state);
  return FALSE;
}

static gboolean
gst_mcvolume_start_checked (GstMcVolume * self)
{
  State *st = self->state;

  GST_OBJECT_LOCK (self);
  Settings s = *self->settings;
  GList *pads = g_list_sort (g_list_copy (GST_ELEMENT (self)->sinkpads),
      compare_pad_index);
  release_pads (st);
  *st = State ();
  for (GList * l = pads; l; l = l->next)
    st->pads.push_back (GST_MCVOLUME_PAD (gst_object_ref (l->data)));
  g_list_free (pads);
  GST_OBJECT_UNLOCK (self);

  if (st->pads.size () < 2) {
    GST_ELEMENT_ERROR (self, CORE, NEGOTIATION,
        ("mcvolume needs at least two sink pads, has %u", (guint) st->pads.size ()),
        ("Link two or more silhouettes to mcvolume's sink_%%u pads"));
    return FALSE;
  }
  if (s.min_views > st->pads.size ()) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
        ("min-views is %u but mcvolume has only %u sink pads", s.min_views,
            (guint) st->pads.size ()), (NULL));
    return FALSE;
  }
  if (s.subpixel > 1 && !s.soft_masks) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
        ("subpixel is %u but soft-masks is false: the sub-pixel test interpolates mask "
            "coverage (set soft-masks=true, and soft-edges=true on silhouettesegment)",
            s.subpixel), (NULL));
    return FALSE;
  }
  st->counters.assign (st->pads.size (), PadCounters ());
  gst_mcvolume_publish_stats (self);
  self->cancel->store (false);
  mcv::TrackerParams tp;
  tp.gate_mm = s.track_gate;
  tp.combine = (mcv::CombineKind) s.combine;
  /* combine=passage: the passage measurement (core/passage.h) with the
   * element's points, sampler seed and cancel flag, so that a flush or a
   * stop gives it up like a set's. */
  tp.max_passage_views = (int) s.max_passage_views;
  tp.passage.max_views = (int) s.max_passage_views;
  tp.passage.estimator.points = s.points;
  tp.passage.estimator.seed = s.seed;
  tp.passage.estimator.cancel = self->cancel;
  st->measurer = std::make_unique<mcv::FrameSetMeasurer> (tp);
  if (!gst_mcvolume_load_cameras (self, s))
    return FALSE;
  gst_mcvolume_update_calibration (self);
  st->top_slot = find_top_slot (st);
  return TRUE;
}

static gboolean
gst_mcvolume_stop (GstAggregator * agg)
{
  GstMcVolume *self = GST_MCVOLUME (agg);
  State *st = self->state;

  GST_INFO_OBJECT (self, "measured %" G_GUINT64_FORMAT " sets, dropped %"
      G_GUINT64_FORMAT " unmatched frames, skipped %" G_GUINT64_FORMAT " sets",
      st->measurer->sets (), st->dropped, st->skipped);
  gst_mcvolume_publish_stats (self);         /* the last run's counters stay readable */
  release_pads (st);
  *st = State ();
  return TRUE;
}

/* Mask caps must match the pad's calibration: a mask of another size would
 * be measured against the wrong pixels. */
static gboolean
gst_mcvolume_sink_event (GstAggregator * agg, GstAggregatorPad * aggpad, GstEvent * event)
{
  GstMcVolume *self = GST_MCVOLUME (agg);
  GstMcVolumePad *pad = GST_MCVOLUME_PAD (aggpad);

  /* A flush must not wait for a measurement under way: the base class
   * takes the stream lock that aggregate() holds, so the flag goes up
   * first, and down again once the flush is over. */
  if (GST_EVENT_TYPE (event) == GST_EVENT_FLUSH_START)
    self->cancel->store (true);
  else if (GST_EVENT_TYPE (event) == GST_EVENT_FLUSH_STOP)
    self->cancel->store (false);

  if (GST_EVENT_TYPE (event) == GST_EVENT_CAPS) {
    GstCaps *caps;
    gst_event_parse_caps (event, &caps);
    GST_OBJECT_LOCK (self);
    const gboolean soft = self->settings->soft_masks;
    const guint subpixel = self->settings->subpixel;
    GST_OBJECT_UNLOCK (self);
    if (!gst_mcvolume_pad_take_caps (pad, GST_ELEMENT (self), caps, soft, subpixel)) {
      gst_event_unref (event);
      return FALSE;
    }
    gst_mcvolume_update_calibration (self);
  }
  return GST_AGGREGATOR_CLASS (gst_mcvolume_parent_class)->sink_event (agg, aggpad, event);
}

/* ------------------------------------------------------------ negotiation */

static GstCaps *
gst_mcvolume_fixate_src_caps (GstAggregator * agg, GstCaps * caps)
{
  GstMcVolume *self = GST_MCVOLUME (agg);
  caps = gst_caps_truncate (caps);
  caps = gst_caps_make_writable (caps);
  GstStructure *st = gst_caps_get_structure (caps, 0);
  if (gst_structure_has_name (st, "video/x-raw")) {
    gint fps_n = 30, fps_d = 1;
    for (GstMcVolumePad * pad : self->state->pads)
      if (pad->state->have_info && pad->state->info.fps_n > 0) {
        fps_n = pad->state->info.fps_n;
        fps_d = pad->state->info.fps_d;
        break;
      }
    gst_structure_fixate_field_nearest_int (st, "width", MCV_ANNOTATION_WIDTH);
    gst_structure_fixate_field_nearest_int (st, "height", MCV_ANNOTATION_HEIGHT);
    gst_structure_fixate_field_nearest_fraction (st, "framerate", fps_n, fps_d);
  }
  return gst_caps_fixate (caps);
}

static gboolean
gst_mcvolume_negotiated_src_caps (GstAggregator * agg, GstCaps * caps)
{
  GstMcVolume *self = GST_MCVOLUME (agg);
  State *st = self->state;
  const GstStructure *s = gst_caps_get_structure (caps, 0);

  st->video_out = gst_structure_has_name (s, "video/x-raw");
  if (st->video_out && !gst_video_info_from_caps (&st->out_info, caps))
    return FALSE;
  GST_INFO_OBJECT (self, "output: %s", st->video_out ? "annotated video" : "JSON records");
  GstAggregatorClass *parent = GST_AGGREGATOR_CLASS (gst_mcvolume_parent_class);
  return parent->negotiated_src_caps ? parent->negotiated_src_caps (agg, caps) : TRUE;
}

/* A flushing seek from downstream: the base class stops the streaming
 * thread before it forwards the seek upstream, so the measurement under way
 * is stopped first. The flag comes down again once the seek is done, also
 * when no source could seek (no flush then reaches the sink pads). */
static gboolean
gst_mcvolume_src_event (GstAggregator * agg, GstEvent * event)
{
  GstMcVolume *self = GST_MCVOLUME (agg);
  bool flushing_seek = false;
  if (GST_EVENT_TYPE (event) == GST_EVENT_SEEK) {
    GstSeekFlags flags;
    gst_event_parse_seek (event, NULL, NULL, &flags, NULL, NULL, NULL, NULL);
    flushing_seek = (flags & GST_SEEK_FLAG_FLUSH) != 0;
  }
  if (flushing_seek)
    self->cancel->store (true);
  const gboolean ret =
      GST_AGGREGATOR_CLASS (gst_mcvolume_parent_class)->src_event (agg, event);
  if (flushing_seek)
    self->cancel->store (false);
  return ret;
}

/* The periodic mcvolume-stats message, posted from the clock's thread. */
static gboolean
gst_mcvolume_stats_tick (GstClock * clock, GstClockTime time, GstClockID id,
    gpointer user_data)
{
  GstMcVolume *self = GST_MCVOLUME (user_data);
  (void) clock;
  (void) id;

  GST_OBJECT_LOCK (self);
  GstStructure *st = stats_structure (*self->stats);
  const GstClockTime base = GST_ELEMENT_CAST (self)->base_time;
  GST_OBJECT_UNLOCK (self);
  gst_structure_set (st, "running-time", G_TYPE_UINT64,
      (guint64) (GST_CLOCK_TIME_IS_VALID (base) && time >= base ? time - base :
          GST_CLOCK_TIME_NONE), NULL);
  gst_element_post_message (GST_ELEMENT (self),
      gst_message_new_element (GST_OBJECT (self), st));
  return TRUE;
}

/* Starts the periodic stats message on the element's clock (going to
 * PLAYING), or stops it (leaving PLAYING). */
static void
gst_mcvolume_schedule_stats (GstMcVolume * self, bool start)
{
  GST_OBJECT_LOCK (self);
  GstClockID old = self->stats_id;
  self->stats_id = NULL;
  const GstClockTime interval = self->settings->stats_interval;
  GST_OBJECT_UNLOCK (self);
  if (old) {
    gst_clock_id_unschedule (old);
    gst_clock_id_unref (old);
  }
  if (!start || interval == 0)
    return;
  GstClock *clock = gst_element_get_clock (GST_ELEMENT (self));
  if (!clock) {
    GST_WARNING_OBJECT (self, "stats-interval is set but the element has no clock: "
        "no mcvolume-stats messages");
    return;
  }
  GstClockID id = gst_clock_new_periodic_id (clock, gst_clock_get_time (clock) + interval,
      interval);
  gst_object_unref (clock);
  if (gst_clock_id_wait_async (id, gst_mcvolume_stats_tick, gst_object_ref (self),
          (GDestroyNotify) gst_object_unref) != GST_CLOCK_OK) {
    GST_WARNING_OBJECT (self, "cannot schedule the mcvolume-stats messages");
    gst_clock_id_unref (id);
    return;
  }
  GST_OBJECT_LOCK (self);
  self->stats_id = id;
  GST_OBJECT_UNLOCK (self);
}

/* Going to READY stops a measurement under way before the base class waits
 * for the streaming thread; the stats messages run while PLAYING. */
static GstStateChangeReturn
gst_mcvolume_change_state (GstElement * element, GstStateChange transition)
{
  GstMcVolume *self = GST_MCVOLUME (element);
  if (transition == GST_STATE_CHANGE_PAUSED_TO_PLAYING)
    gst_mcvolume_schedule_stats (self, true);
  else if (transition == GST_STATE_CHANGE_PLAYING_TO_PAUSED)
    gst_mcvolume_schedule_stats (self, false);
  if (transition == GST_STATE_CHANGE_PAUSED_TO_READY)
    self->cancel->store (true);
  else if (transition == GST_STATE_CHANGE_READY_TO_PAUSED)
    self->cancel->store (false);
  return GST_ELEMENT_CLASS (gst_mcvolume_parent_class)->change_state (element, transition);
}

/* ------------------------------------------------------------- class init */

static void
gst_mcvolume_class_init (GstMcVolumeClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS (klass);
  GstAggregatorClass *agg_class = GST_AGGREGATOR_CLASS (klass);

  gobject_class->set_property = gst_mcvolume_set_property;
  gobject_class->get_property = gst_mcvolume_get_property;
  gobject_class->finalize = gst_mcvolume_finalize;

  /**
   * GstMcVolume:rig:
   *
   * A rig calibration file (YAML, XML or JSON; the keys of
   * docs/CALIBRATION.md) whose `camera_N` calibrates pad `sink_N`. A pad's
   * own `calibration` or inline matrices take precedence. Read when the element
   * starts: an unreadable file, a missing key or a bad matrix fails the state
   * change with an error naming the file and the key.
   */
  props ().Add (gobject_class,
      g_param_spec_string ("rig", "Rig",
          "Path of a rig calibration file: camera_N calibrates sink_N (a pad's own "
          "calibration overrides it)", NULL, MCV_PARAM_RW_READY),
      &Settings::rig);
  /**
   * GstMcVolume:points:
   *
   * Points drawn in the bounding box for one measurement (one object in
   * one set). The standard error falls as 1/sqrt(points) for sampler=random and
   * faster for sampler=sobol. With target-rel-error set it is the first batch.
   */
  props ().Add (gobject_class,
      g_param_spec_uint64 ("points", "Points",
          "Points drawn in the bounding box per measurement", 1, G_MAXUINT32, 100000,
          MCV_PARAM_RW_PLAYING),
      &Settings::points);
  /**
   * GstMcVolume:sampler:
   *
   * How the points are drawn: `random` (uniform pseudo-random points,
   * the paper's) or `sobol` (scrambled Sobol' points, a randomized quasi-Monte
   * Carlo rule with a smaller error for the same points, its standard error
   * estimated from independent scramblings).
   */
  props ().Add (gobject_class,
      g_param_spec_enum ("sampler", "Sampler", "How the points are drawn",
          gst_mcvolume_sampler_get_type (), GST_MCVOLUME_SAMPLER_SOBOL,
          MCV_PARAM_RW_PLAYING),
      &Settings::sampler);
  /**
   * GstMcVolume:seed:
   *
   * Seed of the point sequence. Set N draws from a seed derived from
   * `seed` and N, so a run with the same input and the same seed gives the
   * same records on any CPU.
   */
  props ().Add (gobject_class,
      g_param_spec_uint64 ("seed", "Seed",
          "Seed of the point sequence (set N uses a seed derived from seed + N), "
          "so a run is reproducible", 0, G_MAXUINT64, 0, MCV_PARAM_RW_PLAYING),
      &Settings::seed);
  /**
   * GstMcVolume:adjustment:
   *
   * The product-dependent factor the volume is multiplied by (the
   * paper's measurement adjustment); `raw-volume` in the record is the volume
   * before it. 1 reports the volume inside the silhouettes as measured.
   */
  props ().Add (gobject_class,
      g_param_spec_double ("adjustment", "Adjustment",
          "Factor applied to the measured volume (the paper's product-dependent "
          "measurement adjustment)", 1e-6, 1e6, 1.0, MCV_PARAM_RW_PLAYING),
      &Settings::adjustment);
  /**
   * GstMcVolume:bounds:
   *
   * How the box the points are drawn in is built: `paper` (the top
   * silhouette's rectangle on the belt, the side views' highest point on the
   * nearest face) or `tight` (the bounds of the intersection of the silhouette
   * cones, which never cut the object and give fewer wasted points).
   */
  props ().Add (gobject_class,
      g_param_spec_enum ("bounds", "Bounds", "How the bounding box is built",
          gst_mcvolume_bounds_get_type (), GST_MCVOLUME_BOUNDS_TIGHT,
          MCV_PARAM_RW_PLAYING),
      &Settings::bounds);
  /**
   * GstMcVolume:post-messages:
   *
   * Post an element message named `mcvolume` on the bus for every
   * record, with the fields of docs/RECORD.md.
   */
  props ().Add (gobject_class,
      g_param_spec_boolean ("post-messages", "Post messages",
          "Post an element message named mcvolume on the bus for every measurement",
          TRUE, MCV_PARAM_RW_PLAYING),
      &Settings::post_messages);
  /**
   * GstMcVolume:gap-buffers:
   *
   * For the JSON output: a set that gives no record (trigger=per-object
   * while no object leaves the view) is marked by an empty buffer flagged GAP
   * instead of a GAP event, for muxers that wait for every track.
   */
  props ().Add (gobject_class,
      g_param_spec_boolean ("gap-buffers", "Gap buffers",
          "JSON output: a set that gives no record (trigger=per-object) is marked by an "
          "empty buffer flagged GAP instead of a GAP event, so that a muxer that waits "
          "for every track (matroskamux, see pipelines/record.sh) keeps waiting for the "
          "records up to the end of stream", FALSE, MCV_PARAM_RW_PLAYING),
      &Settings::gap_buffers);
  /**
   * GstMcVolume:sync-tolerance:
   *
   * Frames of one set lie within +- this many nanoseconds of the set's
   * running time; a frame older than twice it belongs to an earlier set and is
   * dropped. 0 means half a frame, taken from the caps.
   */
  props ().Add (gobject_class,
      g_param_spec_uint64 ("sync-tolerance", "Sync tolerance",
          "Frames of one set lie within +- this (ns) of the set's running time "
          "(a window of twice it); 0 = half a frame", 0, G_MAXUINT64, 0, MCV_PARAM_RW_PLAYING),
      &Settings::sync_tolerance);
  /**
   * GstMcVolume:min-views:
   *
   * Sets with fewer views than this (cameras late, missing or ended) are
   * skipped and counted in `stats`, not measured.
   */
  props ().Add (gobject_class,
      g_param_spec_uint ("min-views", "Minimum views",
          "Sets with fewer views (late or ended cameras) are skipped", 2, 64, 2,
          MCV_PARAM_RW_READY),
      &Settings::min_views);
  /**
   * GstMcVolume:density:
   *
   * Density in g/cm^3: when above 0 each record also carries `mass`
   * (g), volume times density.
   */
  props ().Add (gobject_class,
      g_param_spec_double ("density", "Density",
          "Density in g/cm^3 to report the mass; 0 = no mass", 0, 100, 0,
          MCV_PARAM_RW_PLAYING),
      &Settings::density);

  /**
   * GstMcVolume:trigger:
   *
   * When a record is emitted: `every-set` (one record per frame set, or
   * one per object when the top view shows several) or `per-object` (objects
   * followed across sets on a moving belt, one record each when it leaves the
   * view).
   */
  props ().Add (gobject_class,
      g_param_spec_enum ("trigger", "Trigger", "When a record is emitted",
          gst_mcvolume_trigger_get_type (), GST_MCVOLUME_TRIGGER_EVERY_SET,
          MCV_PARAM_RW_READY),
      &Settings::trigger);
  /**
   * GstMcVolume:combine:
   *
   * With trigger=per-object: how the sets where an object is fully in
   * view are combined into its record: `median` or `mean` of their volumes,
   * or `passage`, one measurement over every view of every set in which the
   * object was inside, clear of the border and alone, each set's cameras
   * placed by the object's displacement along the belt (docs/PIPELINES.md;
   * its record adds `views-used`, `alignment-residual` and `set-volume`, the
   * sets' median, docs/RECORD.md). It takes up to about a second of CPU per
   * object, on the streaming thread, when the object leaves the view.
   */
  props ().Add (gobject_class,
      g_param_spec_enum ("combine", "Combine",
          "trigger=per-object: how an object's sets are combined (median, mean, or passage: "
          "one measurement over every view of its passage)",
          gst_mcvolume_combine_get_type (), GST_MCVOLUME_COMBINE_MEDIAN, MCV_PARAM_RW_READY),
      &Settings::combine);
  /**
   * GstMcVolume:border-margin:
   *
   * With trigger=per-object: an object is measured only in the sets
   * where its silhouette keeps at least this many pixels from every image
   * border in every view.
   */
  props ().Add (gobject_class,
      g_param_spec_uint ("border-margin", "Border margin",
          "trigger=per-object: an object is measured only in sets where its silhouette "
          "keeps this many pixels from every image border", 0, 1000, 4, MCV_PARAM_RW_READY),
      &Settings::border_margin);
  /**
   * GstMcVolume:min-object-area:
   *
   * Connected regions of the top view smaller than this many pixels
   * are not taken as objects (specks, crumbs).
   */
  props ().Add (gobject_class,
      g_param_spec_uint ("min-object-area", "Minimum object area",
          "Top-view silhouettes smaller than this (px) are not objects", 1, G_MAXINT, 200,
          MCV_PARAM_RW_READY),
      &Settings::min_object_area);
  /**
   * GstMcVolume:track-gate:
   *
   * With trigger=per-object: the largest move in millimetres of an
   * object's footprint on the belt between two sets, beyond its predicted
   * motion, still taken as the same object. Until an object has been seen
   * twice its whole move counts, so the gate must cover the belt's travel
   * between two sets (belt speed / frame rate); the element warns when
   * objects move further.
   */
  props ().Add (gobject_class,
      g_param_spec_double ("track-gate", "Track gate",
          "trigger=per-object: largest move (mm) of an object's footprint between sets, "
          "beyond its predicted motion, still taken as the same object", 1, 1000, 30,
          MCV_PARAM_RW_READY),
      &Settings::track_gate);

  /**
   * GstMcVolume:max-passage-views:
   *
   * With combine=passage: the most views kept for one object's passage
   * (its masks cropped to the object's region); beyond it the sets are
   * evenly thinned, the first and the last kept. Bounds the memory and the
   * time of one passage measurement, which grow with it.
   */
  props ().Add (gobject_class,
      g_param_spec_uint ("max-passage-views", "Maximum passage views",
          "combine=passage: the most views (cropped masks) kept for one object's passage; "
          "beyond it the sets are evenly thinned", 10, 100000, 240, MCV_PARAM_RW_READY),
      &Settings::max_passage_views);

  /**
   * GstMcVolume:method:
   *
   * How the volume inside the box is counted: `monte-carlo` (the
   * paper's method), `carving` (a regular voxel grid, the paper's comparison)
   * or `stratified` (points drawn only in the cells the silhouettes leave
   * undecided).
   */
  props ().Add (gobject_class,
      g_param_spec_enum ("method", "Method", "How the volume inside the box is counted",
          gst_mcvolume_method_get_type (), GST_MCVOLUME_METHOD_MONTE_CARLO,
          MCV_PARAM_RW_PLAYING),
      &Settings::method);
  /**
   * GstMcVolume:voxels:
   *
   * With method=carving: voxels of the regular grid in the box (the
   * grid is as close to cubic cells as the box allows).
   */
  props ().Add (gobject_class,
      g_param_spec_uint64 ("voxels", "Voxels", "method=carving: voxels in the box",
          8, G_MAXUINT32, 100000, MCV_PARAM_RW_PLAYING),
      &Settings::voxels);
  /**
   * GstMcVolume:cells:
   *
   * With method=stratified: cells the box is divided into before any
   * point is drawn. At most 4194304, whose classification takes about 150 MB.
   */
  props ().Add (gobject_class,
      g_param_spec_uint64 ("cells", "Cells",
          "method=stratified: cells the box is divided into (each classified inside, outside "
          "or undecided by the silhouettes; at most 4194304, whose classification takes "
          "about 150 MB)", 8, MCV_MAX_CELLS, 32768, MCV_PARAM_RW_PLAYING),
      &Settings::cells);
  /**
   * GstMcVolume:soft-masks:
   *
   * The masks carry per-pixel coverage 0..255 (silhouettesegment
   * soft-edges=true) instead of 0/255: a point is inside a view where the
   * coverage is at least 128. False: inside wherever the mask is non-zero.
   */
  props ().Add (gobject_class,
      g_param_spec_boolean ("soft-masks", "Soft masks",
          "The masks carry per-pixel object coverage 0..255 (silhouettesegment "
          "soft-edges=true): inside where at least 128; false: inside where non-zero",
          FALSE, MCV_PARAM_RW_READY),
      &Settings::soft_masks);
  /**
   * GstMcVolume:subpixel:
   *
   * With soft-masks=true: locate each silhouette's outline to 1/N of a
   * pixel by interpolating the coverage bilinearly at the projected point. 1
   * tests the pixel the point falls in.
   */
  props ().Add (gobject_class,
      g_param_spec_uint ("subpixel", "Sub-pixel factor",
          "soft-masks=true: locate each silhouette's outline to 1/N px (the coverage "
          "interpolated bilinearly at the projected point, inside from one half; tested on "
          "an N-times finer grid); 1 = the pixel the point falls in", 1, 16, 1,
          MCV_PARAM_RW_READY),
      &Settings::subpixel);
  /**
   * GstMcVolume:target-rel-error:
   *
   * With method=monte-carlo: keep drawing points, in batches of
   * `points`, until the relative standard error is below this or
   * `max-points` are drawn; the record's `points` says how many were used. 0
   * turns it off.
   */
  props ().Add (gobject_class,
      g_param_spec_double ("target-rel-error", "Target relative error",
          "method=monte-carlo: draw more points, from 'points' on, until the relative "
          "standard error is "
          "below this (the record says how many were used); 0 = off", 0, 1, 0,
          MCV_PARAM_RW_PLAYING),
      &Settings::target_rel_error);
  /**
   * GstMcVolume:max-points:
   *
   * With target-rel-error: the most points one measurement may draw.
   */
  props ().Add (gobject_class,
      g_param_spec_uint64 ("max-points", "Maximum points",
          "target-rel-error: the most points one measurement may draw", 1, G_MAXUINT32,
          10000000, MCV_PARAM_RW_PLAYING),
      &Settings::max_points);
  /**
   * GstMcVolume:check-views:
   *
   * Check every set's silhouettes against each other and the
   * calibration: a view whose silhouette the other views cannot explain (a
   * swapped or moved camera, frames of another rig) is named in the record's
   * `inconsistent-views` and the record is not complete.
   */
  props ().Add (gobject_class,
      g_param_spec_boolean ("check-views", "Check views",
          "Check every set's silhouettes against each other and the calibration, and name "
          "the views that disagree in the record's inconsistent-views (docs/RECORD.md)",
          TRUE, MCV_PARAM_RW_PLAYING),
      &Settings::check_views);
  /**
   * GstMcVolume:lane-id:
   *
   * The name of the production lane this element measures, echoed in every
   * record's `lane` and the first part of its `id`. Give each lane of a
   * plant its own, so that records of several lanes in one store keep
   * distinct ids. The default is `lane0`.
   */
  props ().Add (gobject_class,
      g_param_spec_string ("lane-id", "Lane id",
          "The production lane's name, echoed in every record's lane and id (give each "
          "lane its own)", "lane0", MCV_PARAM_RW_READY),
      &Settings::lane_id);
  /**
   * GstMcVolume:calibration-hash:
   *
   * SHA-256 (hex) of the cameras in use, in pad order, as the records'
   * `calibration` field: the same cameras give the same hash whether they
   * come from a rig file, a pad's calibration file or inline pad
   * properties (docs/RECORD.md says of which numbers). Known from start for
   * cameras read from files; a pad with inline matrices completes it at
   * its first caps. NULL before the element first starts.
   */
  prop_calibration_hash = props ().AddCustom (gobject_class,
      g_param_spec_string ("calibration-hash", "Calibration hash",
          "SHA-256 of the cameras in use in a canonical form (the records' calibration "
          "field)", NULL, MCV_PARAM_RO));
  /**
   * GstMcVolume:stats-interval:
   *
   * Every this many nanoseconds of the pipeline clock, while PLAYING,
   * post an element message named `mcvolume-stats` holding the `stats`
   * structure and the running time it was taken at (see the element's
   * documentation). 0, the default, posts none.
   */
  props ().Add (gobject_class,
      g_param_spec_uint64 ("stats-interval", "Stats interval",
          "Post the stats as an element message mcvolume-stats every this many ns of the "
          "pipeline clock while PLAYING; 0 = never", 0, G_MAXUINT64, 0, MCV_PARAM_RW_READY),
      &Settings::stats_interval);
  /**
   * GstMcVolume:stats:
   *
   * What the element has done since it last started (kept after it stops),
   * as a structure named `mcvolume-stats`: `sets` (guint64, sets measured),
   * `skipped` (guint64, sets not measured: fewer than min-views, or
   * per-object sets without the top view), `dropped` (guint64, frames
   * dropped as older than their set), `records` (guint64, records emitted),
   * `cancelled` (guint64, measurements stopped by a flush or a stop),
   * `objects` (guint64, objects followed now with trigger=per-object, 0
   * otherwise), `last-running-time` (guint64, ns, of the last set), and
   * `pads`, an array
   * of `pad` structures with `name`, `frames` (frames measured), `dropped`,
   * `gaps` (GAP events or empty buffers), `missing` (sets measured without
   * this pad) and `out-of-step` (boolean: its frames fall outside the other
   * cameras' sets now).
   */
  prop_stats = props ().AddCustom (gobject_class,
      g_param_spec_boxed ("stats", "Statistics",
          "Counters of sets measured, skipped and cancelled, records emitted, and per pad "
          "frames measured, dropped, gaps and sets missed (mcvolume-stats structure)",
          GST_TYPE_STRUCTURE, MCV_PARAM_RO));

  gst_element_class_add_static_pad_template_with_gtype (element_class, &src_template,
      GST_TYPE_AGGREGATOR_PAD);
  {
    GstCaps *caps = gst_caps_from_string (MCV_MASK_CAPS);
    gst_element_class_add_pad_template (element_class,
        gst_pad_template_new_with_gtype ("sink_%u", GST_PAD_SINK, GST_PAD_REQUEST, caps,
            GST_TYPE_MCVOLUME_PAD));
    gst_caps_unref (caps);
  }
  gst_element_class_set_static_metadata (element_class, "Monte Carlo volume",
      "Filter/Analyzer/Video",
      "Measures an object's volume from the silhouettes of calibrated cameras by the "
      "Monte Carlo method, as a bus message, a meta and a JSON line per record",
      "gst-mcvolume developers");

  element_class->change_state = GST_DEBUG_FUNCPTR (gst_mcvolume_change_state);
  element_class->request_new_pad = GST_DEBUG_FUNCPTR (gst_mcvolume_request_new_pad);
  element_class->release_pad = GST_DEBUG_FUNCPTR (gst_mcvolume_release_pad);

  agg_class->start = GST_DEBUG_FUNCPTR (gst_mcvolume_start);
  agg_class->stop = GST_DEBUG_FUNCPTR (gst_mcvolume_stop);
  agg_class->sink_event = GST_DEBUG_FUNCPTR (gst_mcvolume_sink_event);
  agg_class->src_event = GST_DEBUG_FUNCPTR (gst_mcvolume_src_event);
  agg_class->aggregate = GST_DEBUG_FUNCPTR (gst_mcvolume_aggregate);
  agg_class->get_next_time = gst_aggregator_simple_get_next_time;
  agg_class->fixate_src_caps = GST_DEBUG_FUNCPTR (gst_mcvolume_fixate_src_caps);
  agg_class->negotiated_src_caps = GST_DEBUG_FUNCPTR (gst_mcvolume_negotiated_src_caps);

  mcv_record_register_custom_meta ();
  gst_type_mark_as_plugin_api (GST_TYPE_MCVOLUME_PAD, (GstPluginAPIFlags) 0);
  gst_type_mark_as_plugin_api (gst_mcvolume_role_get_type (), (GstPluginAPIFlags) 0);
  gst_type_mark_as_plugin_api (gst_mcvolume_sampler_get_type (), (GstPluginAPIFlags) 0);
  gst_type_mark_as_plugin_api (gst_mcvolume_bounds_get_type (), (GstPluginAPIFlags) 0);
  gst_type_mark_as_plugin_api (gst_mcvolume_trigger_get_type (), (GstPluginAPIFlags) 0);
  gst_type_mark_as_plugin_api (gst_mcvolume_combine_get_type (), (GstPluginAPIFlags) 0);
  gst_type_mark_as_plugin_api (gst_mcvolume_method_get_type (), (GstPluginAPIFlags) 0);
}

static void
gst_mcvolume_init (GstMcVolume * self)
{
  self->settings = new Settings ();
  self->state = new State ();
  self->stats = new Stats ();
  self->cancel = new std::atomic<bool> (false);
  self->stats_id = NULL;
}
