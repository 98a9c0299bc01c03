/* gst-mcvolume
 *
 * mcvolume: matches one silhouette per camera by running time and measures
 * the object's volume by the Monte Carlo method.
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
 * - `missing` (string list): pads without a frame in the set
 * - `incomplete-views` (string list): pads whose silhouette is empty or cut
 * - `shared-views` (string list): with several objects in view, pads where
 *   this object's silhouette merges with a neighbour's (the volume is then
 *   an upper bound)
 * - `inconsistent-views` (string list): pads whose silhouette the other
 *   views and the calibration cannot explain (swapped or moved cameras,
 *   frames of another rig); the record is then not complete
 * - `sampler`, `bounds` (strings; `sampler` ends in `-stratified` with
 *   method=stratified, whose points and hits are the undecided cells');
 *   `note` (string) when no volume could be
 *   computed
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

#include "gstmcvolume.h"
#include "gstmcvolumemeta.h"
#include "gstmcvutil.h"

#include <gst/video/video.h>

#include "core/annotate.h"
#include "core/bounds.h"
#include "core/calibration.h"
#include "core/mask_extent.h"
#include "core/measure.h"
#include "core/objects.h"
#include "core/tracker.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <memory>
#include <new>
#include <mutex>
#include <string>
#include <vector>

GST_DEBUG_CATEGORY_STATIC (gst_mcvolume_debug);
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

/* ------------------------------------------------------------------ enums */

static GType
gst_mcvolume_role_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_MCVOLUME_ROLE_AUTO, "Top or side from the camera's viewing direction", "auto"},
    {GST_MCVOLUME_ROLE_TOP, "The camera above the belt", "top"},
    {GST_MCVOLUME_ROLE_SIDE, "A camera beside the belt", "side"},
    {0, NULL, NULL},
  };
  return mcv_enum_type_once (&type, "GstMcVolumeRole", values);
}

static GType
gst_mcvolume_sampler_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_MCVOLUME_SAMPLER_RANDOM, "Uniform pseudo-random points (the paper's)", "random"},
    {GST_MCVOLUME_SAMPLER_SOBOL,
        "Randomized quasi-Monte Carlo: scrambled Sobol' points", "sobol"},
    {0, NULL, NULL},
  };
  return mcv_enum_type_once (&type, "GstMcVolumeSampler", values);
}

static GType
gst_mcvolume_bounds_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_MCVOLUME_BOUNDS_PAPER,
        "The paper's box: top rectangle on the belt, side top point on the nearest face",
        "paper"},
    {GST_MCVOLUME_BOUNDS_TIGHT,
        "Bounds of the intersection of the silhouette cones (never cuts the object)",
        "tight"},
    {0, NULL, NULL},
  };
  return mcv_enum_type_once (&type, "GstMcVolumeBounds", values);
}

static GType
gst_mcvolume_trigger_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_MCVOLUME_TRIGGER_EVERY_SET, "One record per frame set (per object when the top "
          "view shows several)", "every-set"},
    {GST_MCVOLUME_TRIGGER_PER_OBJECT, "One record per object, when it leaves the view: "
          "followed across sets on a moving belt, combined over the sets where it is "
          "fully inside every view", "per-object"},
    {0, NULL, NULL},
  };
  return mcv_enum_type_once (&type, "GstMcVolumeTrigger", values);
}

static GType
gst_mcvolume_combine_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_MCVOLUME_COMBINE_MEDIAN, "Median of the per-set volumes", "median"},
    {GST_MCVOLUME_COMBINE_MEAN, "Mean of the per-set volumes", "mean"},
    {0, NULL, NULL},
  };
  return mcv_enum_type_once (&type, "GstMcVolumeCombine", values);
}

static GType
gst_mcvolume_method_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_MCVOLUME_METHOD_MONTE_CARLO, "Monte Carlo points in the box (the paper's method)",
        "monte-carlo"},
    {GST_MCVOLUME_METHOD_CARVING, "Space carving: voxels of a regular grid in the box whose "
          "centres project inside every silhouette (the paper's comparison)", "carving"},
    {GST_MCVOLUME_METHOD_STRATIFIED, "Monte Carlo points only in the box's cells that the "
          "silhouettes do not decide: cells surely inside count whole, cells surely outside "
          "not at all ('cells' of them; volume is not box-volume x hits / points)",
        "stratified"},
    {0, NULL, NULL},
  };
  return mcv_enum_type_once (&type, "GstMcVolumeMethod", values);
}

/* -------------------------------------------------------------------- pad */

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

enum
{
  PROP_PAD_0,
  PROP_PAD_CALIBRATION,
  PROP_PAD_CAMERA_MATRIX,
  PROP_PAD_DISTORTION,
  PROP_PAD_ROTATION,
  PROP_PAD_TRANSLATION,
  PROP_PAD_ROLE,
};

G_DEFINE_TYPE (GstMcVolumePad, gst_mcvolume_pad, GST_TYPE_AGGREGATOR_PAD);

static GValue *
pad_array_for_prop (GstMcVolumePad * pad, guint prop_id)
{
  switch (prop_id) {
    case PROP_PAD_CAMERA_MATRIX:
      return &pad->camera_matrix;
    case PROP_PAD_DISTORTION:
      return &pad->distortion;
    case PROP_PAD_ROTATION:
      return &pad->rotation;
    case PROP_PAD_TRANSLATION:
      return &pad->translation;
    default:
      return NULL;
  }
}

static void
gst_mcvolume_pad_set_property (GObject * object, guint prop_id,
    const GValue * value, GParamSpec * pspec)
{
  GstMcVolumePad *pad = GST_MCVOLUME_PAD (object);

  GST_OBJECT_LOCK (pad);
  switch (prop_id) {
    case PROP_PAD_CALIBRATION:
      g_free (pad->calibration);
      pad->calibration = g_value_dup_string (value);
      break;
    case PROP_PAD_CAMERA_MATRIX:
    case PROP_PAD_DISTORTION:
    case PROP_PAD_ROTATION:
    case PROP_PAD_TRANSLATION:
      g_value_copy (value, g_value_reset (pad_array_for_prop (pad, prop_id)));
      break;
    case PROP_PAD_ROLE:
      pad->role = (GstMcVolumeRole) g_value_get_enum (value);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (pad);
}

static void
gst_mcvolume_pad_get_property (GObject * object, guint prop_id, GValue * value,
    GParamSpec * pspec)
{
  GstMcVolumePad *pad = GST_MCVOLUME_PAD (object);

  GST_OBJECT_LOCK (pad);
  switch (prop_id) {
    case PROP_PAD_CALIBRATION:
      g_value_set_string (value, pad->calibration);
      break;
    case PROP_PAD_CAMERA_MATRIX:
    case PROP_PAD_DISTORTION:
    case PROP_PAD_ROTATION:
    case PROP_PAD_TRANSLATION:
      g_value_copy (pad_array_for_prop (pad, prop_id), value);
      break;
    case PROP_PAD_ROLE:
      g_value_set_enum (value, pad->role);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (pad);
}

static void
gst_mcvolume_pad_finalize (GObject * object)
{
  GstMcVolumePad *pad = GST_MCVOLUME_PAD (object);

  g_free (pad->calibration);
  g_value_unset (&pad->camera_matrix);
  g_value_unset (&pad->distortion);
  g_value_unset (&pad->rotation);
  g_value_unset (&pad->translation);
  delete pad->state;
  G_OBJECT_CLASS (gst_mcvolume_pad_parent_class)->finalize (object);
}

static GParamSpec *
array_param (const gchar * name, const gchar * nick, const gchar * blurb)
{
  return gst_param_spec_array (name, nick, blurb,
      g_param_spec_double ("value", "Value", "One value", -G_MAXDOUBLE,
          G_MAXDOUBLE, 0, MCV_PARAM_RW), MCV_PARAM_RW_READY);
}

static void
gst_mcvolume_pad_class_init (GstMcVolumePadClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);

  gobject_class->set_property = gst_mcvolume_pad_set_property;
  gobject_class->get_property = gst_mcvolume_pad_get_property;
  gobject_class->finalize = gst_mcvolume_pad_finalize;

  g_object_class_install_property (gobject_class, PROP_PAD_CALIBRATION,
      g_param_spec_string ("calibration", "Calibration",
          "Path of this camera's calibration file (OpenCV FileStorage, "
          "DESIGN.md keys); overrides the element's rig for this pad", NULL,
          MCV_PARAM_RW_READY));
  g_object_class_install_property (gobject_class, PROP_PAD_CAMERA_MATRIX,
      array_param ("camera-matrix", "Camera matrix",
          "Inline camera matrix K: 9 doubles, row-major (used when no "
          "calibration file is given; the image size comes from the caps)"));
  g_object_class_install_property (gobject_class, PROP_PAD_DISTORTION,
      array_param ("distortion", "Distortion",
          "Inline distortion coefficients, OpenCV's model: 0, 4, 5, 8, 12 or 14 doubles"));
  g_object_class_install_property (gobject_class, PROP_PAD_ROTATION,
      array_param ("rotation", "Rotation",
          "Inline rotation world to camera: 9 doubles, row-major"));
  g_object_class_install_property (gobject_class, PROP_PAD_TRANSLATION,
      array_param ("translation", "Translation",
          "Inline translation world to camera: 3 doubles, mm"));
  g_object_class_install_property (gobject_class, PROP_PAD_ROLE,
      g_param_spec_enum ("role", "Role",
          "Whether this camera is the top view (used by bounds=paper)",
          gst_mcvolume_role_get_type (), GST_MCVOLUME_ROLE_AUTO, MCV_PARAM_RW_READY));
}

static void
gst_mcvolume_pad_init (GstMcVolumePad * pad)
{
  pad->calibration = NULL;
  g_value_init (&pad->camera_matrix, GST_TYPE_ARRAY);
  g_value_init (&pad->distortion, GST_TYPE_ARRAY);
  g_value_init (&pad->rotation, GST_TYPE_ARRAY);
  g_value_init (&pad->translation, GST_TYPE_ARRAY);
  pad->role = GST_MCVOLUME_ROLE_AUTO;
  pad->state = new PadState ();
}

/* ---------------------------------------------------------------- element */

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
  GstMcVolumeMethod method = GST_MCVOLUME_METHOD_MONTE_CARLO;
  guint64 voxels = 100000;
  guint64 cells = 32768;
  gboolean soft_masks = FALSE;
  guint subpixel = 1;
  gdouble target_rel_error = 0.0;
  guint64 max_points = 10000000;
  gboolean check_views = TRUE;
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
  GstClockTime last_running_time = GST_CLOCK_TIME_NONE;
  std::vector<std::string> names;
  std::vector<PadCounters> pads;
};

struct State
{
  std::vector<GstMcVolumePad *> pads;   /* frozen at start(), sink order */
  std::vector<PadCounters> counters;    /* one per pad, in pads' order */
  guint64 sets = 0;                     /* measured sets */
  guint64 dropped = 0;                  /* frames dropped as unmatched */
  guint64 skipped = 0;                  /* sets with fewer than min-views */
  guint64 records = 0;                  /* records emitted */
  guint64 cancelled = 0;                /* measurements stopped by a flush or stop */
  gint top_slot = -1;                   /* the top camera's pad (find_top_slot) */
  bool warned_no_top = false;           /* per-object sets without the top view */
  std::vector<GstMcVolumePad *> ended;  /* pads warned about ending early */
  std::unique_ptr<mcv::ObjectTracker> tracker = std::make_unique<mcv::ObjectTracker> ();
  GstClockTime last_duration = GST_CLOCK_TIME_NONE;
  bool video_out = false;               /* src negotiated video/x-raw */
  GstVideoInfo out_info;
  std::vector<mcv::MaskExtent> extents; /* this set's masks, scanned once (buffers kept) */
};

/* Drops start()'s references to the pads: in stop(), when start() fails
 * (the base class then does not call stop()), and at finalize. */
static void
release_pads (State * st)
{
  for (GstMcVolumePad * p : st->pads)
    gst_object_unref (p);
  st->pads.clear ();
}

struct _GstMcVolume
{
  GstAggregator parent;

  Settings *settings;   /* under the object lock */
  State *state;         /* start()/stop() and the streaming thread */
  Stats *stats;         /* under the object lock: a copy of the state's counters */
  /* Set on a flush or on going to READY: a measurement under way stops at
   * its next chunk of points (mcv::Cancelled). */
  std::atomic<bool> *cancel;
};

enum
{
  PROP_0,
  PROP_RIG,
  PROP_POINTS,
  PROP_SAMPLER,
  PROP_SEED,
  PROP_ADJUSTMENT,
  PROP_BOUNDS,
  PROP_POST_MESSAGES,
  PROP_GAP_BUFFERS,
  PROP_SYNC_TOLERANCE,
  PROP_MIN_VIEWS,
  PROP_DENSITY,
  PROP_TRIGGER,
  PROP_COMBINE,
  PROP_BORDER_MARGIN,
  PROP_MIN_OBJECT_AREA,
  PROP_TRACK_GATE,
  PROP_METHOD,
  PROP_VOXELS,
  PROP_CELLS,
  PROP_SOFT_MASKS,
  PROP_SUBPIXEL,
  PROP_TARGET_REL_ERROR,
  PROP_MAX_POINTS,
  PROP_STATS,
  PROP_CHECK_VIEWS,
};

/* The most cells method=stratified may divide the box into: its
 * classification keeps about 34 bytes per cell (150 MB here). */
#define MCV_MAX_CELLS (1u << 22)
/* The most bytes one view's sub-pixel mask may take (soft-masks, subpixel). */
#define MCV_MAX_SUBPIXEL_MASK_BYTES (G_GUINT64_CONSTANT (256) << 20)

static void gst_mcvolume_child_proxy_init (gpointer g_iface, gpointer iface_data);

G_DEFINE_TYPE_WITH_CODE (GstMcVolume, gst_mcvolume, GST_TYPE_AGGREGATOR,
    G_IMPLEMENT_INTERFACE (GST_TYPE_CHILD_PROXY, gst_mcvolume_child_proxy_init);
    GST_DEBUG_CATEGORY_INIT (gst_mcvolume_debug, "mcvolume", 0,
        "Monte Carlo volume measurement"));
GST_ELEMENT_REGISTER_DEFINE (mcvolume, "mcvolume", GST_RANK_NONE, GST_TYPE_MCVOLUME);

static void
gst_mcvolume_set_property (GObject * object, guint prop_id, const GValue * value,
    GParamSpec * pspec)
{
  GstMcVolume *self = GST_MCVOLUME (object);
  Settings *s = self->settings;

  GST_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_RIG:{
      const gchar *rig = g_value_get_string (value);
      s->rig = rig ? rig : "";
      break;
    }
    case PROP_POINTS:
      s->points = g_value_get_uint64 (value);
      break;
    case PROP_SAMPLER:
      s->sampler = (GstMcVolumeSampler) g_value_get_enum (value);
      break;
    case PROP_SEED:
      s->seed = g_value_get_uint64 (value);
      break;
    case PROP_ADJUSTMENT:
      s->adjustment = g_value_get_double (value);
      break;
    case PROP_BOUNDS:
      s->bounds = (GstMcVolumeBounds) g_value_get_enum (value);
      break;
    case PROP_POST_MESSAGES:
      s->post_messages = g_value_get_boolean (value);
      break;
    case PROP_GAP_BUFFERS:
      s->gap_buffers = g_value_get_boolean (value);
      break;
    case PROP_SYNC_TOLERANCE:
      s->sync_tolerance = g_value_get_uint64 (value);
      break;
    case PROP_MIN_VIEWS:
      s->min_views = g_value_get_uint (value);
      break;
    case PROP_DENSITY:
      s->density = g_value_get_double (value);
      break;
    case PROP_TRIGGER:
      s->trigger = (GstMcVolumeTrigger) g_value_get_enum (value);
      break;
    case PROP_COMBINE:
      s->combine = (GstMcVolumeCombine) g_value_get_enum (value);
      break;
    case PROP_BORDER_MARGIN:
      s->border_margin = g_value_get_uint (value);
      break;
    case PROP_MIN_OBJECT_AREA:
      s->min_object_area = g_value_get_uint (value);
      break;
    case PROP_TRACK_GATE:
      s->track_gate = g_value_get_double (value);
      break;
    case PROP_METHOD:
      s->method = (GstMcVolumeMethod) g_value_get_enum (value);
      break;
    case PROP_VOXELS:
      s->voxels = g_value_get_uint64 (value);
      break;
    case PROP_CELLS:
      s->cells = g_value_get_uint64 (value);
      break;
    case PROP_SOFT_MASKS:
      s->soft_masks = g_value_get_boolean (value);
      break;
    case PROP_SUBPIXEL:
      s->subpixel = g_value_get_uint (value);
      break;
    case PROP_TARGET_REL_ERROR:
      s->target_rel_error = g_value_get_double (value);
      break;
    case PROP_MAX_POINTS:
      s->max_points = g_value_get_uint64 (value);
      break;
    case PROP_CHECK_VIEWS:
      s->check_views = g_value_get_boolean (value);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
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
  const Settings *s = self->settings;

  GST_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_RIG:
      g_value_set_string (value, s->rig.empty ()? NULL : s->rig.c_str ());
      break;
    case PROP_POINTS:
      g_value_set_uint64 (value, s->points);
      break;
    case PROP_SAMPLER:
      g_value_set_enum (value, s->sampler);
      break;
    case PROP_SEED:
      g_value_set_uint64 (value, s->seed);
      break;
    case PROP_ADJUSTMENT:
      g_value_set_double (value, s->adjustment);
      break;
    case PROP_BOUNDS:
      g_value_set_enum (value, s->bounds);
      break;
    case PROP_POST_MESSAGES:
      g_value_set_boolean (value, s->post_messages);
      break;
    case PROP_GAP_BUFFERS:
      g_value_set_boolean (value, s->gap_buffers);
      break;
    case PROP_SYNC_TOLERANCE:
      g_value_set_uint64 (value, s->sync_tolerance);
      break;
    case PROP_MIN_VIEWS:
      g_value_set_uint (value, s->min_views);
      break;
    case PROP_DENSITY:
      g_value_set_double (value, s->density);
      break;
    case PROP_TRIGGER:
      g_value_set_enum (value, s->trigger);
      break;
    case PROP_COMBINE:
      g_value_set_enum (value, s->combine);
      break;
    case PROP_BORDER_MARGIN:
      g_value_set_uint (value, s->border_margin);
      break;
    case PROP_MIN_OBJECT_AREA:
      g_value_set_uint (value, s->min_object_area);
      break;
    case PROP_TRACK_GATE:
      g_value_set_double (value, s->track_gate);
      break;
    case PROP_METHOD:
      g_value_set_enum (value, s->method);
      break;
    case PROP_VOXELS:
      g_value_set_uint64 (value, s->voxels);
      break;
    case PROP_CELLS:
      g_value_set_uint64 (value, s->cells);
      break;
    case PROP_SOFT_MASKS:
      g_value_set_boolean (value, s->soft_masks);
      break;
    case PROP_SUBPIXEL:
      g_value_set_uint (value, s->subpixel);
      break;
    case PROP_TARGET_REL_ERROR:
      g_value_set_double (value, s->target_rel_error);
      break;
    case PROP_MAX_POINTS:
      g_value_set_uint64 (value, s->max_points);
      break;
    case PROP_STATS:
      g_value_take_boxed (value, stats_structure (*self->stats));
      break;
    case PROP_CHECK_VIEWS:
      g_value_set_boolean (value, s->check_views);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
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

static std::vector<double>
array_values (const GValue * array)
{
  std::vector<double> out (gst_value_array_get_size (array));
  if (!out.empty () &&
      mcv_value_array_to_doubles (array, out.data (), (gint) out.size ()) < 0)
    out.clear ();
  return out;
}

/* Index N of a pad named sink_N, or -1. */
static gint
pad_index (GstPad * pad)
{
  const gchar *name = GST_OBJECT_NAME (pad);
  guint64 n;
  if (!g_str_has_prefix (name, "sink_") ||
      !g_ascii_string_to_unsigned (name + 5, 10, 0, G_MAXINT, &n, NULL))
    return -1;
  return (gint) n;
}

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
  for (GstMcVolumePad * pad : self->state->pads) {
    const gchar *pad_name = GST_OBJECT_NAME (pad);
    PadState *ps = pad->state;
    *ps = PadState ();

    GST_OBJECT_LOCK (pad);
    std::string file = pad->calibration ? pad->calibration : "";
    std::vector<double> K = array_values (&pad->camera_matrix);
    std::vector<double> dist = array_values (&pad->distortion);
    std::vector<double> R = array_values (&pad->rotation);
    std::vector<double> t = array_values (&pad->translation);
    GST_OBJECT_UNLOCK (pad);

    if (!file.empty ()) {
      try {
        ps->camera = mcv::LoadCamera (file);
      } catch (const mcv::CalibrationError & e) {
        GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
            ("Pad %s: cannot use calibration file '%s'", pad_name, file.c_str ()),
            ("%s", e.what ()));
        return FALSE;
      }
      ps->camera_from_file = true;
      ps->have_camera = true;
      ps->source = file;
    } else if (!K.empty () || !R.empty () || !t.empty ()) {
      /* Checked now without the image size, completed and checked again from the caps. */
      std::string source = std::string ("pad ") + pad_name;
      try {
        ps->camera = mcv::CameraFromArrays (0, 0, K, dist, R, t, source);
      } catch (const mcv::CalibrationError & e) {
        GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
            ("Pad %s: invalid inline calibration", pad_name), ("%s", e.what ()));
        return FALSE;
      }
      ps->source = source + " (inline)";
    } else {
      const gint n = pad_index (GST_PAD (pad));
      if (!rig.empty () && n >= 0 && n < (gint) rig.size ()) {
        ps->camera = rig[n];
        ps->camera_from_file = true;
        ps->have_camera = true;
        ps->source = s.rig + ": camera_" + std::to_string (n);
      } else if (!rig.empty ()) {
        GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
            ("Pad %s has no calibration: rig file '%s' holds %u cameras (camera_0 .. "
                "camera_%u)", pad_name, s.rig.c_str (), (guint) rig.size (),
                (guint) rig.size () - 1), (NULL));
        return FALSE;
      } else {
        GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
            ("Pad %s has no calibration", pad_name),
            ("Set %s::calibration=FILE, the inline camera-matrix/rotation/translation, "
                "or the element's rig=FILE", pad_name));
        return FALSE;
      }
    }
  }
  return TRUE;
}

/* -------------------------------------------------------------- lifecycle */

static gint
compare_pad_index (gconstpointer a, gconstpointer b)
{
  return pad_index (GST_PAD (a)) - pad_index (GST_PAD (b));
}

/* Copies the streaming state's counters for the stats property. */
static void
publish_stats (GstMcVolume * self)
{
  const State *st = self->state;
  GST_OBJECT_LOCK (self);
  Stats *out = self->stats;
  out->sets = st->sets;
  out->skipped = st->skipped;
  out->dropped = st->dropped;
  out->records = st->records;
  out->cancelled = st->cancelled;
  out->pads = st->counters;
  out->names.clear ();
  for (GstMcVolumePad * p : st->pads)
    out->names.push_back (GST_OBJECT_NAME (p));
  GST_OBJECT_UNLOCK (self);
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
    GST_OBJECT_LOCK (pad);
    const bool top = pad->role == GST_MCVOLUME_ROLE_TOP;
    GST_OBJECT_UNLOCK (pad);
    if (top)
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
  publish_stats (self);
  self->cancel->store (false);
  mcv::TrackerParams tp;
  tp.gate_mm = s.track_gate;
  tp.combine = s.combine == GST_MCVOLUME_COMBINE_MEAN ?
      mcv::CombineKind::kMean : mcv::CombineKind::kMedian;
  st->tracker = std::make_unique<mcv::ObjectTracker> (tp);
  if (!gst_mcvolume_load_cameras (self, s))
    return FALSE;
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
      st->sets, st->dropped, st->skipped);
  publish_stats (self);         /* the last run's counters stay readable */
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
    GstVideoInfo info;
    gst_event_parse_caps (event, &caps);
    if (!gst_video_info_from_caps (&info, caps)
        || GST_VIDEO_INFO_FORMAT (&info) != GST_VIDEO_FORMAT_GRAY8) {
      GST_ELEMENT_ERROR (self, STREAM, FORMAT,
          ("Pad %s: expects GRAY8 silhouette masks", GST_OBJECT_NAME (pad)),
          ("caps %" GST_PTR_FORMAT, caps));
      gst_event_unref (event);
      return FALSE;
    }
    PadState *ps = pad->state;
    if (ps->camera_from_file) {
      if (ps->camera.width != info.width || ps->camera.height != info.height) {
        GST_ELEMENT_ERROR (self, STREAM, FORMAT,
            ("Pad %s: mask is %dx%d but its calibration (%s) is for %dx%d images",
                GST_OBJECT_NAME (pad), info.width, info.height, ps->source.c_str (),
                ps->camera.width, ps->camera.height),
            ("keys image_width, image_height of %s", ps->source.c_str ()));
        gst_event_unref (event);
        return FALSE;
      }
    } else if (ps->have_info && (ps->info.width != info.width
            || ps->info.height != info.height)) {
      /* The inline camera matrix was taken for the first caps' size, as
       * a file's is for its image_width and image_height. */
      GST_ELEMENT_ERROR (self, STREAM, FORMAT,
          ("Pad %s: mask size changed from %dx%d to %dx%d, but its inline calibration "
              "(%s) is for %dx%d images", GST_OBJECT_NAME (pad), ps->info.width,
              ps->info.height, info.width, info.height, ps->source.c_str (),
              ps->info.width, ps->info.height),
          ("camera-matrix of %s; a new size needs a new calibration", GST_OBJECT_NAME (pad)));
      gst_event_unref (event);
      return FALSE;
    } else {
      ps->camera.width = info.width;
      ps->camera.height = info.height;
      try {
        mcv::ValidateInlineCamera (ps->camera, ps->source);
      } catch (const mcv::CalibrationError & e) {
        GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
            ("Pad %s: inline calibration does not fit %dx%d masks", GST_OBJECT_NAME (pad),
                info.width, info.height), ("%s", e.what ()));
        gst_event_unref (event);
        return FALSE;
      }
      ps->have_camera = true;
    }
    GST_OBJECT_LOCK (self);
    const gboolean soft = self->settings->soft_masks;
    const guint64 f = self->settings->subpixel;
    GST_OBJECT_UNLOCK (self);
    const guint64 fine_bytes = (guint64) info.width * info.height * f * f;
    if (soft && fine_bytes > MCV_MAX_SUBPIXEL_MASK_BYTES) {
      guint64 most = 1;
      while ((guint64) info.width * info.height * (most + 1) * (most + 1) <=
          MCV_MAX_SUBPIXEL_MASK_BYTES)
        most++;
      GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
          ("subpixel=%u on %dx%d masks (pad %s) needs %" G_GUINT64_FORMAT " MB per view, "
              "more than the %" G_GUINT64_FORMAT " MB allowed: use subpixel=%" G_GUINT64_FORMAT
              " or less", (guint) f, info.width, info.height, GST_OBJECT_NAME (pad),
              fine_bytes >> 20, MCV_MAX_SUBPIXEL_MASK_BYTES >> 20, most), (NULL));
      gst_event_unref (event);
      return FALSE;
    }
    ps->info = info;
    ps->have_info = true;
  }
  return GST_AGGREGATOR_CLASS (gst_mcvolume_parent_class)->sink_event (agg, aggpad, event);
}

/* ------------------------------------------------------------- measuring */

static GstStructure *
record_to_structure (const mcv::MeasurementRecord & r)
{
  const mcv::Box & b = r.estimate.box;
  GValue box = G_VALUE_INIT;
  const gdouble bounds[6] = { b.x_l, b.x_u, b.y_l, b.y_u, b.z_l, b.z_u };
  g_value_init (&box, GST_TYPE_ARRAY);
  mcv_value_array_from_doubles (&box, bounds, 6);

  GstStructure *st = gst_structure_new ("mcvolume",
      "volume", G_TYPE_DOUBLE, r.volume_cm3 (),
      "stderr", G_TYPE_DOUBLE, r.stderr_cm3 (),
      "raw-volume", G_TYPE_DOUBLE, r.raw_volume_cm3 (),
      "adjustment", G_TYPE_DOUBLE, r.estimate.adjustment,
      "points", G_TYPE_UINT64, (guint64) r.estimate.points,
      "hits", G_TYPE_UINT64, (guint64) r.estimate.hits,
      "hit-fraction", G_TYPE_DOUBLE, r.estimate.hit_fraction (),
      "box-volume", G_TYPE_DOUBLE, r.box_volume_cm3 (),
      "views", G_TYPE_UINT, (guint) r.views,
      "complete", G_TYPE_BOOLEAN, (gboolean) r.complete,
      "object-id", G_TYPE_INT64, (gint64) r.object_id,
      "set", G_TYPE_UINT64, (guint64) r.set_index,
      "pts", G_TYPE_UINT64, (guint64) (r.pts_ns >= 0 ? r.pts_ns : GST_CLOCK_TIME_NONE),
      "running-time", G_TYPE_UINT64,
      (guint64) (r.running_time_ns >= 0 ? r.running_time_ns : GST_CLOCK_TIME_NONE),
      "sampler", G_TYPE_STRING, r.sampler.c_str (),
      "bounds", G_TYPE_STRING, r.bounds.c_str (), NULL);
  gst_structure_take_value (st, "box", &box);
  if (r.has_mass ())
    gst_structure_set (st, "mass", G_TYPE_DOUBLE, r.mass_g (), NULL);
  for (const auto & [field, names] : {std::pair < const char *,
          const std::vector < std::string > *>("missing", &r.missing),
          std::pair < const char *,
          const std::vector < std::string > *>("incomplete-views", &r.incomplete_views),
          std::pair < const char *,
          const std::vector < std::string > *>("shared-views", &r.shared_views),
          std::pair < const char *,
          const std::vector < std::string > *>("inconsistent-views",
          &r.inconsistent_views)}) {
    GValue list = G_VALUE_INIT;
    g_value_init (&list, GST_TYPE_LIST);
    for (const std::string & n : *names) {
      GValue v = G_VALUE_INIT;
      g_value_init (&v, G_TYPE_STRING);
      g_value_set_string (&v, n.c_str ());
      gst_value_list_append_and_take_value (&list, &v);
    }
    gst_structure_take_value (st, field, &list);
  }
  if (!r.sets.empty ()) {
    GValue sets = G_VALUE_INIT;
    g_value_init (&sets, GST_TYPE_ARRAY);
    for (guint64 index : r.sets) {
      GValue v = G_VALUE_INIT;
      g_value_init (&v, G_TYPE_UINT64);
      g_value_set_uint64 (&v, index);
      gst_value_array_append_and_take_value (&sets, &v);
    }
    gst_structure_take_value (st, "sets", &sets);
  }
  if (r.spread_mm3 >= 0)
    gst_structure_set (st, "spread", G_TYPE_DOUBLE, r.spread_mm3 / 1000.0, NULL);
  if (!r.note.empty ())
    gst_structure_set (st, "note", G_TYPE_STRING, r.note.c_str (), NULL);
  return st;
}

static void
record_to_meta (const mcv::MeasurementRecord & r, GstMcVolumeMeta * m)
{
  const mcv::Box & b = r.estimate.box;
  m->volume = r.volume_cm3 ();
  m->stderr_ = r.stderr_cm3 ();
  m->raw_volume = r.raw_volume_cm3 ();
  m->adjustment = r.estimate.adjustment;
  m->points = r.estimate.points;
  m->hits = r.estimate.hits;
  const gdouble bounds[6] = { b.x_l, b.x_u, b.y_l, b.y_u, b.z_l, b.z_u };
  std::copy (bounds, bounds + 6, m->box);
  m->box_volume = r.box_volume_cm3 ();
  m->views = (guint) r.views;
  m->complete = r.complete;
  m->object_id = r.object_id;
  m->pts = r.pts_ns >= 0 ? (GstClockTime) r.pts_ns : GST_CLOCK_TIME_NONE;
  m->running_time = r.running_time_ns >= 0 ? (GstClockTime) r.running_time_ns :
      GST_CLOCK_TIME_NONE;
  m->mass = r.has_mass ()? r.mass_g () : -1.0;
  m->shared_views = (guint) r.shared_views.size ();
}

struct Head
{
  GstMcVolumePad *pad;
  GstBuffer *buffer;            /* owned */
  GstClockTime running_time;
  GstClockTime pts;
  size_t slot;                  /* index in State::pads */
  bool gap;                     /* no frame: a GAP or an empty buffer */
};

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
      gst_message_new_element (GST_OBJECT (self), record_to_structure (rec)));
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
  record_to_meta (rec, gst_buffer_add_mcvolume_meta (out));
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
  for (const mcv::MeasurementRecord & r : emitted)
    record_to_meta (r, gst_buffer_add_mcvolume_meta (out));
  GST_BUFFER_PTS (out) = pts;
  GST_BUFFER_DURATION (out) = duration;
  advance_position (agg, pts, duration);
  self->state->records += emitted.size ();
  return gst_aggregator_finish_buffer (agg, out);
}

static mcv::MeasureParams
measure_params (const Settings & s, guint64 set_index, gint top)
{
  mcv::MeasureParams mp;
  mp.estimator.points = s.points;
  mp.estimator.sampler = s.sampler == GST_MCVOLUME_SAMPLER_RANDOM ?
      mcv::SamplerKind::kRandom : mcv::SamplerKind::kSobol;
  mp.estimator.seed = mcv::MixSeed (s.seed + set_index);
  mp.estimator.adjustment = s.adjustment;
  mp.bounds = s.bounds == GST_MCVOLUME_BOUNDS_PAPER ?
      mcv::BoundsKind::kPaper : mcv::BoundsKind::kTight;
  mp.top_view = top;
  mp.density_g_cm3 = s.density;
  switch (s.method) {
    case GST_MCVOLUME_METHOD_CARVING:
      mp.method = mcv::MethodKind::kCarving;
      break;
    case GST_MCVOLUME_METHOD_STRATIFIED:
      mp.method = mcv::MethodKind::kStratified;
      break;
    default:
      mp.method = mcv::MethodKind::kMonteCarlo;
      break;
  }
  mp.voxels = s.voxels;
  mp.cells = s.cells;
  mp.soft_masks = s.soft_masks;
  mp.subpixel = (int) s.subpixel;
  mp.target_rel_error = s.target_rel_error;
  mp.max_points = std::max (s.max_points, s.points);
  mp.check_consistency = s.check_views;
  return mp;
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

/* Where each head stands against the set being formed. */
enum class HeadFate
{
  kInSet,                       /* takes part in the set */
  kStale,                       /* older than the set: dropped */
  kAhead,                       /* newer than the set: kept for a later one */
};

/* The set is the largest group of heads within a window of twice the
 * tolerance (ties: the newest group, so that a camera that lags keeps
 * being caught up with, as a set anchored at the newest frame would);
 * heads older than it are stale, heads newer than it wait for their own
 * set. With the default tolerance (half a frame) free-running cameras of
 * any phase always fall into one set; a camera whose clock is out of step
 * with the others is left out of their sets instead of stopping them. */
static std::vector<HeadFate>
place_heads (const std::vector<Head> & heads, GstClockTime tolerance, GstClockTime * set_time)
{
  std::vector<HeadFate> fate (heads.size (), HeadFate::kInSet);
  /* Saturated: any sync-tolerance is a valid setting. */
  const GstClockTime window = tolerance > G_MAXUINT64 / 2 ? G_MAXUINT64 : 2 * tolerance;
  size_t best_count = 0;
  GstClockTime best_end = GST_CLOCK_TIME_NONE;
  for (const Head & end : heads) {
    if (!GST_CLOCK_TIME_IS_VALID (end.running_time))
      continue;
    size_t count = 0;
    for (const Head & h : heads)
      if (GST_CLOCK_TIME_IS_VALID (h.running_time) && h.running_time <= end.running_time &&
          end.running_time - h.running_time < window)
        count++;
    if (count > best_count || (count == best_count && end.running_time > best_end)) {
      best_count = count;
      best_end = end.running_time;
    }
  }
  *set_time = best_end;
  if (!GST_CLOCK_TIME_IS_VALID (best_end))
    return fate;
  for (size_t i = 0; i < heads.size (); ++i) {
    const GstClockTime rt = heads[i].running_time;
    if (!GST_CLOCK_TIME_IS_VALID (rt))
      continue;
    if (rt <= best_end && best_end - rt >= window)
      fate[i] = HeadFate::kStale;
    else if (rt > best_end)
      fate[i] = HeadFate::kAhead;
  }
  return fate;
}

/* Signed time of a head against the set, for messages. */
static gdouble
offset_seconds (GstClockTime rt, GstClockTime set_time)
{
  return ((gdouble) rt - (gdouble) set_time) / GST_SECOND;
}

/* A pad whose frames fall outside the other cameras' sets set after set
 * is out of step: said once per episode, with the offset. A camera one
 * frame off at start-up is not an episode. */
#define MCV_OUT_OF_STEP_SETS 3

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
  return out;
}

/* Everything measured of one set: the records to emit and what the
 * operator's view shows. */
struct SetResult
{
  std::vector<mcv::MeasurementRecord> records;
  std::vector<mcv::MeasurementRecord> shown;
};

/* Measures one set of mapped views (lib does the work; this picks the
 * path for the trigger). May throw: mcv::Cancelled, std::bad_alloc, or
 * another std::exception, which the caller turns into an element error. */
static void
measure_set (GstMcVolume * self, const Settings & s, std::vector<mcv::View> &views,
    const std::vector<std::string> &names, gint top_index,
    const std::vector<std::string> &missing, GstClockTime anchor_pts,
    GstClockTime set_time, SetResult * out)
{
  State *st = self->state;
  const guint64 set_index = st->sets;
  auto stamp = [&](mcv::MeasurementRecord & r) {
    r.missing = missing;
    if (!r.missing.empty ())
      r.complete = false;
    r.views = (int) views.size ();
    r.set_index = set_index;
    r.pts_ns = GST_CLOCK_TIME_IS_VALID (anchor_pts) ? (gint64) anchor_pts : -1;
    r.running_time_ns = GST_CLOCK_TIME_IS_VALID (set_time) ? (gint64) set_time : -1;
  };
  mcv::MeasureParams mp = measure_params (s, set_index, top_index);
  mp.estimator.cancel = self->cancel;
  mcv::SeparateParams sp;
  sp.min_area_px = (int) s.min_object_area;
  sp.margin_px = (int) s.border_margin;
  /* Each mask is read once, and only where its extent is used: the top
   * view's decides whether several objects are in view, and with one
   * object all of them serve Measure's checks and box. Without the top
   * view, objects cannot be told apart: one measurement of the set. */
  st->extents.resize (views.size ());
  std::vector<mcv::ObjectViews> objects;
  if (top_index >= 0) {
    if (s.trigger != GST_MCVOLUME_TRIGGER_PER_OBJECT)
      mcv::ScanMask (views[top_index].mask, &st->extents[top_index]);
    if (s.trigger == GST_MCVOLUME_TRIGGER_PER_OBJECT ||
        mcv::CountObjects (views[top_index].mask, st->extents[top_index],
            sp.min_area_px) > 1)
      objects = mcv::SeparateObjects (views, top_index, sp);
  }

  if (s.trigger == GST_MCVOLUME_TRIGGER_PER_OBJECT) {
    std::vector<mcv::Observation> seen;
    for (mcv::ObjectViews & obj : objects) {
      mcv::Observation o;
      o.footprint_mm = obj.footprint_mm;
      o.record = mcv::MeasureObject (obj, names, mp);
      stamp (o.record);
      o.clear = obj.bounded && obj.clear_of_border && o.record.complete;
      out->shown.push_back (o.record);
      seen.push_back (std::move (o));
    }
    out->records = st->tracker->Update (seen);
    for (const mcv::MeasurementRecord & r : out->records)
      out->shown.push_back (r);
  } else if (objects.size () > 1) {
    /* Several objects in one set: each measured on its own. */
    for (mcv::ObjectViews & obj : objects) {
      mcv::MeasurementRecord r = mcv::MeasureObject (obj, names, mp);
      stamp (r);
      out->records.push_back (std::move (r));
    }
  } else {
    /* Soft masks are made hard inside Measure, which then scans those. */
    if (!mp.soft_masks)
      for (size_t i = 0; i < views.size (); ++i)
        if ((gint) i != top_index)
          mcv::ScanMask (views[i].mask, &st->extents[i]);
    mcv::MeasurementRecord r = mp.soft_masks || top_index < 0 ?
        mcv::Measure (views, names, mp) : mcv::Measure (views, names, mp, st->extents);
    stamp (r);
    out->records.push_back (std::move (r));
  }
  st->sets++;
  if (s.trigger != GST_MCVOLUME_TRIGGER_PER_OBJECT)
    out->shown = out->records;
}

static GstFlowReturn
gst_mcvolume_aggregate (GstAggregator * agg, gboolean timeout)
{
  GstMcVolume *self = GST_MCVOLUME (agg);
  State *st = self->state;

  GST_OBJECT_LOCK (self);
  const Settings s = *self->settings;
  GST_OBJECT_UNLOCK (self);

  /* 1. The head of every pad that has one. */
  std::vector<Head> heads;
  bool all_eos = true;
  for (size_t slot = 0; slot < st->pads.size (); ++slot) {
    GstMcVolumePad *pad = st->pads[slot];
    GstAggregatorPad *ap = GST_AGGREGATOR_PAD (pad);
    GstBuffer *buf = gst_aggregator_pad_peek_buffer (ap);
    if (!buf) {
      if (!gst_aggregator_pad_is_eos (ap))
        all_eos = false;
      continue;
    }
    all_eos = false;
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
  if (heads.empty ()) {
    if (!all_eos)
      return GST_FLOW_OK;
    /* End of stream: objects still in view are measured from the sets they
     * had, and reported now. */
    const std::vector<mcv::MeasurementRecord> last = st->tracker->Finish ();
    if (!last.empty ()) {
      GstFlowReturn ret = gst_mcvolume_push_records (self, last, GST_CLOCK_TIME_NONE,
          st->last_duration, s.post_messages, s.gap_buffers);
      publish_stats (self);
      if (ret != GST_FLOW_OK)
        return ret;
    }
    return GST_FLOW_EOS;
  }
  auto release = [&heads] () {
    for (Head & h : heads)
      gst_buffer_unref (h.buffer);
  };

  /* 2. Which heads form the set. */
  GstClockTime min_duration = GST_CLOCK_TIME_NONE;
  for (const Head & h : heads) {
    GstClockTime d = frame_duration (h.pad->state, h.buffer);
    if (GST_CLOCK_TIME_IS_VALID (d) && !h.gap)
      min_duration = GST_CLOCK_TIME_IS_VALID (min_duration) ? std::min (min_duration, d) : d;
  }
  GstClockTime tolerance = s.sync_tolerance;
  if (tolerance == 0)
    tolerance = GST_CLOCK_TIME_IS_VALID (min_duration) ? min_duration / 2 : GST_SECOND / 60;
  GstClockTime set_time;
  const std::vector<HeadFate> fate = place_heads (heads, tolerance, &set_time);

  /* Older heads belong to a set that cannot be completed: dropped, and the
   * set waits for those pads' next frames (a camera one frame behind
   * catches up) unless the pad has been out of step for a while. */
  bool wait = false;
  for (size_t i = 0; i < heads.size (); ++i) {
    if (fate[i] != HeadFate::kStale)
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
  if (wait) {
    release ();
    publish_stats (self);
    return GST_FLOW_OK;         /* called again when the next frames are queued */
  }

  /* 3. The set's views: mapped masks of the heads in it. */
  std::vector<mcv::View> views;
  std::vector<std::string> names;
  std::vector<std::string> missing;
  std::vector<GstVideoFrame> frames (heads.size ());
  std::vector<bool> mapped (heads.size (), false);
  std::vector<size_t> view_slots;
  GstFlowReturn ret = GST_FLOW_OK;
  const Head *anchor = NULL;
  for (size_t slot = 0; slot < st->pads.size (); ++slot) {
    GstMcVolumePad *pad = st->pads[slot];
    size_t i = 0;
    while (i < heads.size () && heads[i].pad != pad)
      i++;
    const bool present = i < heads.size ();
    if (present && fate[i] == HeadFate::kAhead) {
      note_out_of_step (self, slot, heads[i].running_time, set_time, true);
    } else if (present && fate[i] == HeadFate::kInSet) {
      note_in_step (self, slot);
    }
    if (present && fate[i] == HeadFate::kInSet && !heads[i].gap) {
      if (!anchor)
        anchor = &heads[i];
      continue;
    }
    missing.push_back (GST_OBJECT_NAME (pad));
    if (present && fate[i] == HeadFate::kInSet && heads[i].gap)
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

  const gint top = st->top_slot;
  gint top_index = -1;
  for (size_t i = 0; i < heads.size () && ret == GST_FLOW_OK; ++i) {
    if (fate[i] != HeadFate::kInSet || heads[i].gap)
      continue;
    PadState *ps = heads[i].pad->state;
    if (!ps->have_info || !ps->have_camera) {
      GST_ELEMENT_ERROR (self, CORE, NEGOTIATION,
          ("Pad %s: data before caps", GST_OBJECT_NAME (heads[i].pad)), (NULL));
      ret = GST_FLOW_NOT_NEGOTIATED;
      break;
    }
    if (!gst_video_frame_map (&frames[i], &ps->info, heads[i].buffer, GST_MAP_READ)) {
      GST_ELEMENT_ERROR (self, STREAM, FAILED,
          ("Pad %s: a mask buffer of %" G_GSIZE_FORMAT " bytes is too small for its %dx%d "
              "caps", GST_OBJECT_NAME (heads[i].pad), gst_buffer_get_size (heads[i].buffer),
              ps->info.width, ps->info.height), (NULL));
      ret = GST_FLOW_ERROR;
      break;
    }
    mapped[i] = true;
    if ((gint) heads[i].slot == top)
      top_index = (gint) views.size ();
    mcv::View view;
    view.camera = ps->camera;
    view.mask = cv::Mat (ps->info.height, ps->info.width, CV_8UC1,
        GST_VIDEO_FRAME_PLANE_DATA (&frames[i], 0),
        GST_VIDEO_FRAME_PLANE_STRIDE (&frames[i], 0));
    views.push_back (view);
    names.push_back (GST_OBJECT_NAME (heads[i].pad));
    view_slots.push_back (heads[i].slot);
  }

  /* 4. Measure (lib), unless too few views or no top view to follow
   * objects by. */
  SetResult result;
  bool measured = false, cancelled = false;
  if (ret == GST_FLOW_OK && views.size () >= s.min_views &&
      s.trigger == GST_MCVOLUME_TRIGGER_PER_OBJECT && top_index < 0) {
    st->skipped++;
    if (!st->warned_no_top) {
      st->warned_no_top = true;
      GST_ELEMENT_WARNING (self, STREAM, FAILED,
          ("trigger=per-object: a set without the top view (%s) cannot follow objects; "
              "such sets are not measured", top >= 0 ?
              GST_OBJECT_NAME (st->pads[top]) : "unknown"),
          ("objects already followed are reported when they leave or at end of stream"));
    }
  } else if (ret == GST_FLOW_OK && views.size () >= s.min_views) {
    try {
      measure_set (self, s, views, names, top_index, missing,
          anchor ? anchor->pts : GST_CLOCK_TIME_NONE, set_time, &result);
      measured = true;
    } catch (const mcv::Cancelled &) {
      /* A flush or a stop: the set is given up, not measured, and its
       * frames are left to the flush (a flush of one pad alone leaves the
       * others' frames for the next set). The base class ends the loop. */
      st->cancelled++;
      cancelled = true;
    } catch (const std::bad_alloc &) {
      GST_ELEMENT_ERROR (self, RESOURCE, NO_SPACE_LEFT,
          ("Out of memory measuring set %" G_GUINT64_FORMAT " with %s", st->sets,
              work_properties (s).c_str ()),
          ("lower the property named, or give the process more memory"));
      ret = GST_FLOW_ERROR;
    } catch (const std::exception & e) {
      GST_ELEMENT_ERROR (self, STREAM, FAILED,
          ("Cannot measure set %" G_GUINT64_FORMAT " (%s)", st->sets,
              work_properties (s).c_str ()), ("%s", e.what ()));
      ret = GST_FLOW_ERROR;
    }
  } else if (ret == GST_FLOW_OK) {
    st->skipped++;
    GST_DEBUG_OBJECT (self, "skipping a set of %u views (min-views %u)",
        (guint) views.size (), s.min_views);
  }
  if (measured) {
    for (size_t slot : view_slots)
      st->counters[slot].frames++;
    for (size_t slot = 0; slot < st->pads.size (); ++slot)
      if (std::find (view_slots.begin (), view_slots.end (), slot) == view_slots.end ())
        st->counters[slot].missing++;
  }

  GstClockTime duration = GST_CLOCK_TIME_NONE;
  for (const Head & h : heads)
    if (!GST_CLOCK_TIME_IS_VALID (duration) && fate[&h - heads.data ()] == HeadFate::kInSet)
      duration = frame_duration (h.pad->state, h.buffer);
  bool pushed = false;
  if (ret == GST_FLOW_OK && measured) {
    if (!gst_mcvolume_ensure_caps (self))
      ret = GST_FLOW_NOT_NEGOTIATED;
    else if (st->video_out) {
      /* The picture needs the masks: drawn before they are unmapped. */
      GstSegment *seg = &GST_AGGREGATOR_PAD (agg->srcpad)->segment;
      GstClockTime pts = GST_CLOCK_TIME_IS_VALID (set_time) ?
          gst_segment_position_from_running_time (seg, GST_FORMAT_TIME, set_time) :
          GST_CLOCK_TIME_NONE;
      ret = gst_mcvolume_push_annotation (self, views, names, result.shown, result.records,
          pts, duration, s.post_messages);
      pushed = true;
    }
  }

  /* 5. The set's frames are done with; heads that wait for a later set
   * stay queued. */
  for (size_t i = 0; i < heads.size (); ++i)
    if (mapped[i])
      gst_video_frame_unmap (&frames[i]);
  for (size_t i = 0; i < heads.size (); ++i) {
    gst_buffer_unref (heads[i].buffer);
    if (fate[i] == HeadFate::kInSet && !cancelled)
      gst_aggregator_pad_drop_buffer (GST_AGGREGATOR_PAD (heads[i].pad));
  }
  st->last_duration = duration;
  if (ret != GST_FLOW_OK || cancelled) {
    publish_stats (self);
    return ret;
  }

  if (timeout && !missing.empty ())
    GST_DEBUG_OBJECT (self, "measured a set without %u late views", (guint) missing.size ());
  if (!pushed)
    ret = gst_mcvolume_push_records (self, result.records, set_time, duration,
        s.post_messages, s.gap_buffers);
  GST_OBJECT_LOCK (self);
  self->stats->last_running_time = set_time;
  GST_OBJECT_UNLOCK (self);
  publish_stats (self);
  return ret;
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

/* Going to READY stops a measurement under way before the base class waits
 * for the streaming thread. */
static GstStateChangeReturn
gst_mcvolume_change_state (GstElement * element, GstStateChange transition)
{
  GstMcVolume *self = GST_MCVOLUME (element);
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

  g_object_class_install_property (gobject_class, PROP_RIG,
      g_param_spec_string ("rig", "Rig",
          "Path of a rig calibration file: camera_N calibrates sink_N (a pad's own "
          "calibration overrides it)", NULL, MCV_PARAM_RW_READY));
  g_object_class_install_property (gobject_class, PROP_POINTS,
      g_param_spec_uint64 ("points", "Points",
          "Points drawn in the bounding box per measurement", 1, G_MAXUINT32, 100000,
          MCV_PARAM_RW_PLAYING));
  g_object_class_install_property (gobject_class, PROP_SAMPLER,
      g_param_spec_enum ("sampler", "Sampler", "How the points are drawn",
          gst_mcvolume_sampler_get_type (), GST_MCVOLUME_SAMPLER_SOBOL,
          MCV_PARAM_RW_PLAYING));
  g_object_class_install_property (gobject_class, PROP_SEED,
      g_param_spec_uint64 ("seed", "Seed",
          "Seed of the point sequence (set N uses a seed derived from seed + N), "
          "so a run is reproducible", 0, G_MAXUINT64, 0, MCV_PARAM_RW_PLAYING));
  g_object_class_install_property (gobject_class, PROP_ADJUSTMENT,
      g_param_spec_double ("adjustment", "Adjustment",
          "Factor applied to the measured volume (the paper's product-dependent "
          "measurement adjustment)", 1e-6, 1e6, 1.0, MCV_PARAM_RW_PLAYING));
  g_object_class_install_property (gobject_class, PROP_BOUNDS,
      g_param_spec_enum ("bounds", "Bounds", "How the bounding box is built",
          gst_mcvolume_bounds_get_type (), GST_MCVOLUME_BOUNDS_TIGHT,
          MCV_PARAM_RW_PLAYING));
  g_object_class_install_property (gobject_class, PROP_POST_MESSAGES,
      g_param_spec_boolean ("post-messages", "Post messages",
          "Post an element message named mcvolume on the bus for every measurement",
          TRUE, MCV_PARAM_RW_PLAYING));
  g_object_class_install_property (gobject_class, PROP_GAP_BUFFERS,
      g_param_spec_boolean ("gap-buffers", "Gap buffers",
          "JSON output: a set that gives no record (trigger=per-object) is marked by an "
          "empty buffer flagged GAP instead of a GAP event, so that a muxer that waits "
          "for every track (matroskamux, see pipelines/record.sh) keeps waiting for the "
          "records up to the end of stream", FALSE, MCV_PARAM_RW_PLAYING));
  g_object_class_install_property (gobject_class, PROP_SYNC_TOLERANCE,
      g_param_spec_uint64 ("sync-tolerance", "Sync tolerance",
          "Frames of one set lie within +- this (ns) of the set's running time "
          "(a window of twice it); 0 = half a frame", 0, G_MAXUINT64, 0, MCV_PARAM_RW_PLAYING));
  g_object_class_install_property (gobject_class, PROP_MIN_VIEWS,
      g_param_spec_uint ("min-views", "Minimum views",
          "Sets with fewer views (late or ended cameras) are skipped", 2, 64, 2,
          MCV_PARAM_RW_READY));
  g_object_class_install_property (gobject_class, PROP_DENSITY,
      g_param_spec_double ("density", "Density",
          "Density in g/cm^3 to report the mass; 0 = no mass", 0, 100, 0,
          MCV_PARAM_RW_PLAYING));

  g_object_class_install_property (gobject_class, PROP_TRIGGER,
      g_param_spec_enum ("trigger", "Trigger", "When a record is emitted",
          gst_mcvolume_trigger_get_type (), GST_MCVOLUME_TRIGGER_EVERY_SET,
          MCV_PARAM_RW_READY));
  g_object_class_install_property (gobject_class, PROP_COMBINE,
      g_param_spec_enum ("combine", "Combine",
          "trigger=per-object: how an object's per-set volumes are combined",
          gst_mcvolume_combine_get_type (), GST_MCVOLUME_COMBINE_MEDIAN, MCV_PARAM_RW_READY));
  g_object_class_install_property (gobject_class, PROP_BORDER_MARGIN,
      g_param_spec_uint ("border-margin", "Border margin",
          "trigger=per-object: an object is measured only in sets where its silhouette "
          "keeps this many pixels from every image border", 0, 1000, 4, MCV_PARAM_RW_READY));
  g_object_class_install_property (gobject_class, PROP_MIN_OBJECT_AREA,
      g_param_spec_uint ("min-object-area", "Minimum object area",
          "Top-view silhouettes smaller than this (px) are not objects", 1, G_MAXINT, 200,
          MCV_PARAM_RW_READY));
  g_object_class_install_property (gobject_class, PROP_TRACK_GATE,
      g_param_spec_double ("track-gate", "Track gate",
          "trigger=per-object: largest move (mm) of an object's footprint between sets, "
          "beyond its predicted motion, still taken as the same object", 1, 1000, 30,
          MCV_PARAM_RW_READY));

  g_object_class_install_property (gobject_class, PROP_METHOD,
      g_param_spec_enum ("method", "Method", "How the volume inside the box is counted",
          gst_mcvolume_method_get_type (), GST_MCVOLUME_METHOD_MONTE_CARLO,
          MCV_PARAM_RW_PLAYING));
  g_object_class_install_property (gobject_class, PROP_VOXELS,
      g_param_spec_uint64 ("voxels", "Voxels", "method=carving: voxels in the box",
          8, G_MAXUINT32, 100000, MCV_PARAM_RW_PLAYING));
  g_object_class_install_property (gobject_class, PROP_CELLS,
      g_param_spec_uint64 ("cells", "Cells",
          "method=stratified: cells the box is divided into (each classified inside, outside "
          "or undecided by the silhouettes; at most 4194304, whose classification takes "
          "about 150 MB)", 8, MCV_MAX_CELLS, 32768, MCV_PARAM_RW_PLAYING));
  g_object_class_install_property (gobject_class, PROP_SOFT_MASKS,
      g_param_spec_boolean ("soft-masks", "Soft masks",
          "The masks carry per-pixel object coverage 0..255 (silhouettesegment "
          "soft-edges=true): inside where at least 128; false: inside where non-zero",
          FALSE, MCV_PARAM_RW_READY));
  g_object_class_install_property (gobject_class, PROP_SUBPIXEL,
      g_param_spec_uint ("subpixel", "Sub-pixel factor",
          "soft-masks=true: locate each silhouette's outline to 1/N px (the coverage "
          "interpolated bilinearly at the projected point, inside from one half; tested on "
          "an N-times finer grid); 1 = the pixel the point falls in", 1, 16, 1,
          MCV_PARAM_RW_READY));
  g_object_class_install_property (gobject_class, PROP_TARGET_REL_ERROR,
      g_param_spec_double ("target-rel-error", "Target relative error",
          "method=monte-carlo: draw more points, from 'points' on, until the relative "
          "standard error is "
          "below this (the record says how many were used); 0 = off", 0, 1, 0,
          MCV_PARAM_RW_PLAYING));
  g_object_class_install_property (gobject_class, PROP_MAX_POINTS,
      g_param_spec_uint64 ("max-points", "Maximum points",
          "target-rel-error: the most points one measurement may draw", 1, G_MAXUINT32,
          10000000, MCV_PARAM_RW_PLAYING));
  /**
   * GstMcVolume:stats:
   *
   * What the element has done since it last started (kept after it stops),
   * as a structure named `mcvolume-stats`: `sets` (guint64, sets measured),
   * `skipped` (guint64, sets not measured: fewer than min-views, or
   * per-object sets without the top view), `dropped` (guint64, frames
   * dropped as older than their set), `records` (guint64, records emitted),
   * `cancelled` (guint64, measurements stopped by a flush or a stop),
   * `last-running-time` (guint64, ns, of the last set), and `pads`, an array
   * of `pad` structures with `name`, `frames` (frames measured), `dropped`,
   * `gaps` (GAP events or empty buffers), `missing` (sets measured without
   * this pad) and `out-of-step` (boolean: its frames fall outside the other
   * cameras' sets now).
   */
  g_object_class_install_property (gobject_class, PROP_CHECK_VIEWS,
      g_param_spec_boolean ("check-views", "Check views",
          "Check every set's silhouettes against each other and the calibration, and name "
          "the views that disagree in the record's inconsistent-views (docs/RECORD.md)",
          TRUE, MCV_PARAM_RW_PLAYING));
  g_object_class_install_property (gobject_class, PROP_STATS,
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
      "Measures an object's volume from the silhouettes of calibrated cameras "
      "(Monte Carlo method). Every measurement is posted as an element message "
      "'mcvolume', attached as GstMcVolumeMeta and sent as one JSON line "
      "(text/x-raw, format=utf8; or an annotated video/x-raw view when downstream asks "
      "for it), with the fields: volume (double, cm^3, adjustment applied), stderr "
      "(double, cm^3), raw-volume (double, cm^3), adjustment (double), points (guint64), "
      "hits (guint64), hit-fraction (double), box (array of 6 doubles x_l x_u y_l y_u "
      "z_l z_u, mm), box-volume (double, cm^3), views (guint), complete (boolean), "
      "object-id (gint64, -1 none), set (guint64), pts and running-time (guint64 ns), "
      "mass (double, g, with density), missing, incomplete-views, shared-views and "
      "inconsistent-views (lists of pad names; shared-views: this object's silhouette "
      "merges with a neighbour's there, so the volume is an upper bound; "
      "inconsistent-views: silhouettes the calibration and the other views cannot "
      "explain), "
      "sampler and bounds (strings; sampler ends in -stratified with method=stratified, "
      "whose points and hits are the undecided cells'), note (string, when no volume "
      "could be computed); "
      "per-object records also sets (list) and spread (cm^3)", "gst-mcvolume developers");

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
}
