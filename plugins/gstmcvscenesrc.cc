// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
/* gst-mcvolume
 *
 * mcvscenesrc: renders one calibrated camera's view of a synthetic object of
 * known volume on the belt (the paper's "simulation").
 *
 * The scene itself is lib's (render/belt_scene.h); this file is the source
 * element around it: 21 documented properties (one a deprecated alias;
 * most of its length), its caps (the frames are written by gstmcvframe.cc)
 * and the timing of a live source.
 */

/**
 * SECTION:element-mcvscenesrc
 * @title: mcvscenesrc
 *
 * A video source that ray-casts one calibrated camera's view of a solid of
 * exactly known volume resting on the belt, so that a whole measuring
 * pipeline can run, and be tested, with no camera attached.
 *
 * The camera is the one-camera file `calibration`, or camera `camera` of the
 * rig file `rig`, or, when neither is set, camera `camera` of the built-in
 * default rig (0 = top, 1..4 = east, north, west, south; the same cameras as
 * `calibration/rig/default-rig.yml` and `calibration/rig/cam0.yml` ..
 * `cam4.yml`). Width and height are the camera's image size; lens
 * distortion in the file is rendered exactly.
 *
 * The object is `shape`: a sphere of `radius`, an ellipsoid of `semi-axes`,
 * Barr's superquadric of `semi-axes` and `exponents`, or a closed triangle
 * mesh read from `mesh` (OBJ, or ASCII or binary STL, in mm). It is turned
 * by `orientation` (yaw, roll, pitch in degrees: R = Rz(yaw) Rx(roll)
 * Ry(pitch)) and placed with its origin at `position` (mm, world frame).
 * Without `position` it rests on the belt (its lowest point at z = 0) with
 * its origin above the default rig centre (80, -50): so `mcvscenesrc
 * camera=N` alone is camera N's view of the paper's ball, r = 36.8 mm,
 * 208.75 cm^3.
 *
 * `style` is the look: `simple` (the default) is the paper's lab and its
 * simulation (black belt, bright object), which the paper's global
 * threshold segments; `realistic` is what a line camera sees, like the
 * development images: a dark-grey belt with black beyond its edges, soft
 * shadows and dark undersides, which needs a segmentation against the empty
 * belt (`output=background` renders it). `supersample` anti-aliases the edges,
 * `blur-sigma` and `noise` imitate a webcam (the noise is seeded by `seed`, so
 * runs repeat exactly). `output=mask` gives the exact silhouette instead
 * (255 where the ray through the pixel centre hits the object, GRAY8
 * preferred), `output=background` the empty belt.
 *
 * `count` objects stand one behind the other along the belt (-x),
 * `spacing` apart. The scene is static: it is rendered once, when the
 * element starts, and the same image is pushed for every buffer with
 * timestamps from the negotiated framerate (default 30/1); with
 * `belt-speed` the objects move along +x and every frame is rendered anew,
 * the objects built once at start (a mesh file is read once) and only moved
 * from frame to frame. With `is-live` the element is a live
 * source that produces frames in real time against the clock, timestamped
 * like a camera by the clock: its first frame is at the next multiple of
 * the frame duration in running time after it starts, so several live
 * sources share one frame grid whenever each of them was started.
 *
 * A calibration or mesh file that cannot be read, or a camera index
 * outside the rig, fails the state change with an error naming the file
 * and the key or property.
 *
 * ## Example launch lines
 * |[
 * gst-launch-1.0 mcvscenesrc camera=1 num-buffers=60 ! videoconvert ! autovideosink
 * ]| Shows the east camera's view of the paper's ball for two seconds.
 * |[
 * gst-launch-1.0 mcvscenesrc rig=calibration/rig/default-rig.yml camera=0 \
 *   shape=superquadric semi-axes="<40.0,28.0,22.0>" exponents="<0.5,0.8>" \
 *   orientation="<30.0,0.0,0.0>" noise=1.5 num-buffers=1 ! pngenc ! \
 *   filesink location=top.png
 * ]| Renders the top view of a rounded box turned by 30 degrees into a PNG.
 */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include "gstmcvscenesrc.h"

#include <gst/video/video.h>


#include <exception>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/calibration.h"
#include "gstmcvframe.h"
#include "gstmcvprops.h"
#include "gstmcvutil.h"
#include "render/belt_scene.h"

GST_DEBUG_CATEGORY_STATIC (gst_mcvscenesrc_debug);
#define GST_CAT_DEFAULT gst_mcvscenesrc_debug

#define SRC_FORMATS "{ BGRx, BGR, RGB, GRAY8, I420 }"


#define DEFAULT_CAMERA 0
#define DEFAULT_SHAPE GST_MCVSCENESRC_SHAPE_SPHERE
#define DEFAULT_RADIUS 36.8
#define DEFAULT_STYLE GST_MCVSCENESRC_STYLE_SIMPLE
#define DEFAULT_NOISE 0.0
#define DEFAULT_BLUR_SIGMA 0.0
#define DEFAULT_SUPERSAMPLE 2
#define DEFAULT_SEED 1
#define DEFAULT_OUTPUT GST_MCVSCENESRC_OUTPUT_IMAGE
#define DEFAULT_IS_LIVE FALSE

namespace {

/* Properties, guarded by the object lock. */
struct Settings
{
  std::string calibration;
  std::string rig;
  int camera = DEFAULT_CAMERA;
  GstMcVolumeSceneSrcShape shape = DEFAULT_SHAPE;
  double radius = DEFAULT_RADIUS;
  double semi_axes[3] = { 40, 30, 25 };
  double exponents[2] = { 1, 1 };
  std::string mesh;
  bool position_set = false;
  double position[3] = { 0, 0, 0 };
  double orientation[3] = { 0, 0, 0 };
  GstMcVolumeSceneSrcStyle style = DEFAULT_STYLE;
  double noise = DEFAULT_NOISE;
  double blur_sigma = DEFAULT_BLUR_SIGMA;
  int supersample = DEFAULT_SUPERSAMPLE;
  guint64 seed = DEFAULT_SEED;
  GstMcVolumeSceneSrcOutput output = DEFAULT_OUTPUT;
  double belt_speed = 0;        /* mm/s along +x; 0: the scene stands still */
  int count = 1;                /* objects, one behind the other along the belt */
  double spacing = 120;         /* mm between consecutive objects' origins */
  std::string bad_value;        /* a malformed array property, reported by start() */
};

/* Running state, set up in start() and negotiate; streaming thread only
 * after that, except the size read by get_caps (under the object lock). */
struct State
{
  bool started = false;
  mcv::Camera camera;
  cv::Mat rendered;             /* BGR image, or GRAY8 mask */
  GstVideoInfo info;
  GstBuffer *frame = nullptr;   /* the rendered image in the negotiated format */
  guint64 n_frames = 0;
  /* Live: index on the frame grid (multiples of the frame duration in
   * running time) of the first frame, from the clock when it is made. */
  guint64 first_index = 0;
  GstClockID clock_id = nullptr; /* live: the wait for the current frame's time */
  bool flushing = false;         /* unlock(): no waiting until unlock_stop() */
  /* What is rendered, as of start(): its objects built once and moved to
   * each frame's places. */
  std::shared_ptr < const mcv::BeltScene > scene;
};

}  // namespace

struct _GstMcVolumeSceneSrc
{
  GstPushSrc parent;
  Settings *settings;
  State *state;
};

G_DEFINE_TYPE_WITH_CODE (GstMcVolumeSceneSrc, gst_mcvscenesrc, GST_TYPE_PUSH_SRC,
    GST_DEBUG_CATEGORY_INIT (gst_mcvscenesrc_debug, "mcvscenesrc", 0,
        "synthetic calibrated-camera scene source"));
GST_ELEMENT_REGISTER_DEFINE (mcvscenesrc, "mcvscenesrc", GST_RANK_NONE, GST_TYPE_MCVSCENESRC);

static GstStaticPadTemplate src_template = GST_STATIC_PAD_TEMPLATE ("src",
    GST_PAD_SRC, GST_PAD_ALWAYS,
    GST_STATIC_CAPS (GST_VIDEO_CAPS_MAKE (SRC_FORMATS)));

GType
gst_mcvscenesrc_shape_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_MCVSCENESRC_SHAPE_SPHERE, "Sphere of radius", "sphere"},
    {GST_MCVSCENESRC_SHAPE_ELLIPSOID, "Ellipsoid of semi-axes", "ellipsoid"},
    {GST_MCVSCENESRC_SHAPE_SUPERQUADRIC, "Barr's superquadric of semi-axes and exponents",
        "superquadric"},
    {GST_MCVSCENESRC_SHAPE_MESH, "Closed triangle mesh from an OBJ or STL file", "mesh"},
    {0, NULL, NULL},
  };
  return mcv_enum_type_once (&type, "GstMcVolumeSceneSrcShape", values);
}

GType
gst_mcvscenesrc_style_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_MCVSCENESRC_STYLE_SIMPLE, "The paper's lab: black belt, bright object", "simple"},
    {GST_MCVSCENESRC_STYLE_REALISTIC,
        "Dark-grey belt, black beyond it, soft shadows, dark undersides", "realistic"},
    {0, NULL, NULL},
  };
  return mcv_enum_type_once (&type, "GstMcVolumeSceneSrcStyle", values);
}

GType
gst_mcvscenesrc_output_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_MCVSCENESRC_OUTPUT_IMAGE, "The camera's image", "image"},
    {GST_MCVSCENESRC_OUTPUT_MASK, "The exact silhouette (255 = object)", "mask"},
    {GST_MCVSCENESRC_OUTPUT_BACKGROUND, "The empty belt", "background"},
    {0, NULL, NULL},
  };
  return mcv_enum_type_once (&type, "GstMcVolumeSceneSrcOutput", values);
}

/* ------------------------------------------------------------ properties */

/* The properties stored in Settings (gstmcvprops.h); the arrays, checked
 * when set, and is-live, which is the base class's, are handled here. */
static McvPropertyTable<Settings> &
props (void)
{
  static McvPropertyTable<Settings> table;
  return table;
}

static guint prop_semi_axes, prop_exponents, prop_position, prop_orientation, prop_is_live;

static void
set_doubles (const GValue * value, double *out, gint n, GstMcVolumeSceneSrc * self,
    const char *name, bool * set = nullptr)
{
  gdouble tmp[8];
  const gint got = mcv_value_array_to_doubles (value, tmp, 8);
  if (got == 0 && set) {
    *set = false;
    return;
  }
  if (got != n) {
    /* Reported as an error when the element starts, not silently ignored. */
    self->settings->bad_value = std::string ("property '") + name + "' needs " +
        std::to_string (n) + " numbers, got " + (got < 0 ? "something else" :
        std::to_string (got));
    GST_WARNING_OBJECT (self, "%s", self->settings->bad_value.c_str ());
    return;
  }
  if (self->settings->bad_value.find (std::string ("'") + name + "'") != std::string::npos)
    self->settings->bad_value.clear ();
  for (gint i = 0; i < n; i++)
    out[i] = tmp[i];
  if (set)
    *set = true;
}

static void
gst_mcvscenesrc_set_property (GObject * object, guint prop_id, const GValue * value,
    GParamSpec * pspec)
{
  GstMcVolumeSceneSrc *self = GST_MCVSCENESRC (object);
  if (prop_id == prop_is_live) {
    gst_base_src_set_live (GST_BASE_SRC (self), g_value_get_boolean (value));
    return;
  }
  GST_OBJECT_LOCK (self);
  Settings & s = *self->settings;
  if (props ().Set (s, prop_id, value)) {
    /* stored */
  } else if (prop_id == prop_semi_axes)
    set_doubles (value, s.semi_axes, 3, self, "semi-axes");
  else if (prop_id == prop_exponents)
    set_doubles (value, s.exponents, 2, self, "exponents");
  else if (prop_id == prop_position)
    set_doubles (value, s.position, 3, self, "position", &s.position_set);
  else if (prop_id == prop_orientation)
    set_doubles (value, s.orientation, 3, self, "orientation");
  else
    G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
  GST_OBJECT_UNLOCK (self);
}

static void
gst_mcvscenesrc_get_property (GObject * object, guint prop_id, GValue * value,
    GParamSpec * pspec)
{
  GstMcVolumeSceneSrc *self = GST_MCVSCENESRC (object);
  if (prop_id == prop_is_live) {
    g_value_set_boolean (value, gst_base_src_is_live (GST_BASE_SRC (self)));
    return;
  }
  GST_OBJECT_LOCK (self);
  const Settings & s = *self->settings;
  if (props ().Get (s, prop_id, value)) {
    /* read */
  } else if (prop_id == prop_semi_axes)
    mcv_value_array_from_doubles (value, s.semi_axes, 3);
  else if (prop_id == prop_exponents)
    mcv_value_array_from_doubles (value, s.exponents, 2);
  else if (prop_id == prop_position) {
    if (s.position_set)
      mcv_value_array_from_doubles (value, s.position, 3);
  } else if (prop_id == prop_orientation)
    mcv_value_array_from_doubles (value, s.orientation, 3);
  else
    G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
  GST_OBJECT_UNLOCK (self);
}

/* ----------------------------------------------------------------- start */

/* The scene the settings describe (lib/render/belt_scene.h); the element's
 * enums are lib's, value for value. */
static_assert ((int) GST_MCVSCENESRC_SHAPE_SPHERE == (int) mcv::SolidKind::kSphere &&
    (int) GST_MCVSCENESRC_SHAPE_ELLIPSOID == (int) mcv::SolidKind::kEllipsoid &&
    (int) GST_MCVSCENESRC_SHAPE_SUPERQUADRIC == (int) mcv::SolidKind::kSuperquadric &&
    (int) GST_MCVSCENESRC_SHAPE_MESH == (int) mcv::SolidKind::kMesh, "shape enums differ");
static_assert ((int) GST_MCVSCENESRC_STYLE_SIMPLE == (int) mcv::SceneStyle::kSimple &&
    (int) GST_MCVSCENESRC_STYLE_REALISTIC == (int) mcv::SceneStyle::kRealistic,
    "style enums differ");
static_assert ((int) GST_MCVSCENESRC_OUTPUT_IMAGE == (int) mcv::SceneOutput::kImage &&
    (int) GST_MCVSCENESRC_OUTPUT_MASK == (int) mcv::SceneOutput::kMask &&
    (int) GST_MCVSCENESRC_OUTPUT_BACKGROUND == (int) mcv::SceneOutput::kBackground,
    "output enums differ");

static mcv::BeltSceneSpec
scene_spec (const Settings & s)
{
  mcv::BeltSceneSpec spec;
  spec.solid = (mcv::SolidKind) s.shape;
  spec.radius = s.radius;
  spec.semi_axes = cv::Vec3d (s.semi_axes[0], s.semi_axes[1], s.semi_axes[2]);
  spec.e1 = s.exponents[0];
  spec.e2 = s.exponents[1];
  spec.mesh = s.mesh;
  spec.orientation = cv::Vec3d (s.orientation[0], s.orientation[1], s.orientation[2]);
  spec.position_set = s.position_set;
  spec.position = cv::Vec3d (s.position[0], s.position[1], s.position[2]);
  spec.style = (mcv::SceneStyle) s.style;
  spec.output = (mcv::SceneOutput) s.output;
  spec.options.noise_sigma = s.noise;
  spec.options.blur_sigma = s.blur_sigma;
  spec.options.supersample = s.supersample;
  spec.options.seed = s.seed;
  spec.belt_speed = s.belt_speed;
  spec.count = s.count;
  spec.spacing = s.spacing;
  return spec;
}

static gboolean
gst_mcvscenesrc_start (GstBaseSrc * src)
{
  GstMcVolumeSceneSrc *self = GST_MCVSCENESRC (src);
  GST_OBJECT_LOCK (self);
  const Settings s = *self->settings;
  GST_OBJECT_UNLOCK (self);

  if (!s.bad_value.empty ()) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS, ("%s", s.bad_value.c_str ()), (NULL));
    return FALSE;
  }
  mcv::Camera camera;
  try {
    camera = mcv::ResolveSceneCamera (s.calibration, s.rig, s.camera);
  } catch (const mcv::CalibrationError & e) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS, ("%s", e.what ()),
        ("calibration file %s, key '%s'", e.file ().c_str (), e.key ().c_str ()));
    return FALSE;
  } catch (const std::exception & e) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS, ("%s", e.what ()), (NULL));
    return FALSE;
  }

  cv::Mat rendered;
  std::shared_ptr < const mcv::BeltScene > scene;
  try {
    scene = std::make_shared < const mcv::BeltScene > (scene_spec (s));
    const std::shared_ptr < const mcv::Shape > first = scene->FirstObject ();
    GST_INFO_OBJECT (self, "rendering %d x %s, %.3f cm^3 each, %dx%d", s.count,
        first->Describe ().c_str (), first->VolumeMm3 () / 1000, camera.width,
        camera.height);
    rendered = scene->Render (camera, 0.0);
  } catch (const std::invalid_argument & e) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS, ("%s", e.what ()), (NULL));
    return FALSE;
  } catch (const std::exception & e) {
    /* LoadMesh: the message names the file (and line). */
    GST_ELEMENT_ERROR (self, RESOURCE, OPEN_READ, ("%s", e.what ()), (NULL));
    return FALSE;
  }

  GST_OBJECT_LOCK (self);
  State & st = *self->state;
  st.camera = camera;
  st.rendered = rendered;
  st.started = true;
  st.n_frames = 0;
  st.first_index = 0;
  st.scene = scene;
  GST_OBJECT_UNLOCK (self);
  return TRUE;
}

static gboolean
gst_mcvscenesrc_stop (GstBaseSrc * src)
{
  GstMcVolumeSceneSrc *self = GST_MCVSCENESRC (src);
  GST_OBJECT_LOCK (self);
  State & st = *self->state;
  st.started = false;
  st.rendered.release ();
  st.scene.reset ();
  gst_clear_buffer (&st.frame);
  GST_OBJECT_UNLOCK (self);
  return TRUE;
}

/* ------------------------------------------------------------------ caps */

static GstCaps *
gst_mcvscenesrc_get_caps (GstBaseSrc * src, GstCaps * filter)
{
  GstMcVolumeSceneSrc *self = GST_MCVSCENESRC (src);
  GstCaps *caps;
  GST_OBJECT_LOCK (self);
  const State & st = *self->state;
  const bool started = st.started;
  const int width = st.camera.width, height = st.camera.height;
  const bool mask = self->settings->output == GST_MCVSCENESRC_OUTPUT_MASK;
  GST_OBJECT_UNLOCK (self);
  if (started) {
    const bool even = width % 2 == 0 && height % 2 == 0;
    /* The mask prefers GRAY8; I420 needs an even size. */
    const char *formats = mask ? (even ? "{ GRAY8, BGRx, BGR, RGB, I420 }" :
        "{ GRAY8, BGRx, BGR, RGB }") : (even ? SRC_FORMATS : "{ BGRx, BGR, RGB, GRAY8 }");
    gchar *str = g_strdup_printf ("video/x-raw, format=(string)%s, width=(int)%d, "
        "height=(int)%d, framerate=(fraction)[1/2147483647, 2147483647/1], "
        "pixel-aspect-ratio=(fraction)1/1", formats, width, height);
    caps = gst_caps_from_string (str);
    g_free (str);
  } else {
    caps = gst_pad_get_pad_template_caps (GST_BASE_SRC_PAD (src));
  }
  if (filter) {
    GstCaps *tmp = gst_caps_intersect_full (filter, caps, GST_CAPS_INTERSECT_FIRST);
    gst_caps_unref (caps);
    caps = tmp;
  }
  return caps;
}

static GstCaps *
gst_mcvscenesrc_fixate (GstBaseSrc * src, GstCaps * caps)
{
  caps = gst_caps_make_writable (caps);
  caps = gst_caps_truncate (caps);
  GstStructure *s = gst_caps_get_structure (caps, 0);
  gst_structure_fixate_field_nearest_fraction (s, "framerate", 30, 1);
  return GST_BASE_SRC_CLASS (gst_mcvscenesrc_parent_class)->fixate (src, caps);
}

static gboolean
gst_mcvscenesrc_set_caps (GstBaseSrc * src, GstCaps * caps)
{
  GstMcVolumeSceneSrc *self = GST_MCVSCENESRC (src);
  GstVideoInfo info;
  if (!gst_video_info_from_caps (&info, caps) || GST_VIDEO_INFO_FPS_N (&info) <= 0) {
    GST_ERROR_OBJECT (self, "unusable caps %" GST_PTR_FORMAT, caps);
    return FALSE;
  }
  GST_OBJECT_LOCK (self);
  State & st = *self->state;
  if (!st.started || info.width != st.camera.width || info.height != st.camera.height) {
    GST_OBJECT_UNLOCK (self);
    GST_ERROR_OBJECT (self, "caps %" GST_PTR_FORMAT " do not match the camera", caps);
    return FALSE;
  }
  const cv::Mat img = st.rendered;
  GST_OBJECT_UNLOCK (self);

  GstBuffer *frame = mcv_buffer_from_mat (img, &info);
  if (!frame)
    return FALSE;
  GST_OBJECT_LOCK (self);
  gst_clear_buffer (&st.frame);
  st.frame = frame;
  st.info = info;
  GST_OBJECT_UNLOCK (self);
  GST_DEBUG_OBJECT (self, "negotiated %" GST_PTR_FORMAT, caps);
  return TRUE;
}

/* ------------------------------------------------------------- streaming */

static GstClockTime
frame_time (const GstVideoInfo * info, guint64 n)
{
  return gst_util_uint64_scale (n, GST_VIDEO_INFO_FPS_D (info) * GST_SECOND,
      GST_VIDEO_INFO_FPS_N (info));
}

static GstFlowReturn
gst_mcvscenesrc_create (GstPushSrc * psrc, GstBuffer ** outbuf)
{
  GstMcVolumeSceneSrc *self = GST_MCVSCENESRC (psrc);
  /* Like a camera that timestamps frames by the clock at capture, and not
   * like a pseudo-live source that GstBaseSrc syncs (which shifts every
   * source's timestamps to the moment its first frame was made): a live
   * source starts at the next multiple of the frame duration in running
   * time and waits on the clock itself, so live sources started at
   * different moments share one frame grid (a late one joins at a later
   * frame). The clock is read before the object lock is taken. */
  GstClock *clock = gst_base_src_is_live (GST_BASE_SRC (psrc)) ?
      gst_element_get_clock (GST_ELEMENT (psrc)) : NULL;
  const GstClockTime base = gst_element_get_base_time (GST_ELEMENT (psrc));
  GstClockTime now = GST_CLOCK_TIME_NONE;
  if (clock) {
    const GstClockTime t = gst_clock_get_time (clock);
    now = t > base ? t - base : 0;
  }
  GST_OBJECT_LOCK (self);
  State & st = *self->state;
  if (st.n_frames == 0 && GST_CLOCK_TIME_IS_VALID (now) && st.frame)
    st.first_index = gst_util_uint64_scale_ceil (now, GST_VIDEO_INFO_FPS_N (&st.info),
        GST_VIDEO_INFO_FPS_D (&st.info) * GST_SECOND);
  if (!st.frame) {
    GST_OBJECT_UNLOCK (self);
    if (clock)
      gst_object_unref (clock);
    GST_ELEMENT_ERROR (self, CORE, NEGOTIATION, ("No format negotiated"), (NULL));
    return GST_FLOW_NOT_NEGOTIATED;
  }
  const guint64 index = st.first_index + st.n_frames;
  GstBuffer *buf;
  if (st.scene && st.scene->spec ().belt_speed != 0 && index > 0) {
    /* The belt moves: this frame's scene, rendered without the lock held. */
    const std::shared_ptr < const mcv::BeltScene > scene = st.scene;
    const mcv::Camera camera = st.camera;
    const GstVideoInfo info = st.info;
    const double seconds = (double) frame_time (&info, index) / GST_SECOND;
    GST_OBJECT_UNLOCK (self);
    cv::Mat img;
    try {
      img = scene->Render (camera, seconds);
    } catch (const std::exception & e) {
      GST_ELEMENT_ERROR (self, STREAM, FAILED, ("%s", e.what ()), (NULL));
      if (clock)
        gst_object_unref (clock);
      return GST_FLOW_ERROR;
    }
    buf = mcv_buffer_from_mat (img, &info);
    if (!buf) {
      GST_ELEMENT_ERROR (self, STREAM, FAILED, ("Cannot convert the rendered frame"), (NULL));
      if (clock)
        gst_object_unref (clock);
      return GST_FLOW_ERROR;
    }
    GST_OBJECT_LOCK (self);
  } else {
    /* A shallow copy: every buffer shares the one rendered image. */
    buf = gst_buffer_copy (st.frame);
  }
  const GstClockTime pts = frame_time (&st.info, index);
  const GstClockTime next = frame_time (&st.info, index + 1);
  GST_BUFFER_PTS (buf) = pts;
  GST_BUFFER_DTS (buf) = GST_CLOCK_TIME_NONE;
  GST_BUFFER_DURATION (buf) = next - pts;
  GST_BUFFER_OFFSET (buf) = index;
  GST_BUFFER_OFFSET_END (buf) = index + 1;
  if (st.n_frames == 0)
    GST_BUFFER_FLAG_SET (buf, GST_BUFFER_FLAG_DISCONT);
  st.n_frames++;
  GstClockReturn waited = GST_CLOCK_OK;
  if (clock && !st.flushing) {
    st.clock_id = gst_clock_new_single_shot_id (clock, base + pts);
    GstClockID id = gst_clock_id_ref (st.clock_id);
    GST_OBJECT_UNLOCK (self);
    waited = gst_clock_id_wait (id, NULL);
    GST_OBJECT_LOCK (self);
    gst_clock_id_unref (st.clock_id);
    st.clock_id = nullptr;
    gst_clock_id_unref (id);
  }
  const bool flushing = st.flushing || waited == GST_CLOCK_UNSCHEDULED;
  GST_OBJECT_UNLOCK (self);
  if (clock)
    gst_object_unref (clock);
  if (flushing) {
    gst_buffer_unref (buf);
    return GST_FLOW_FLUSHING;
  }
  *outbuf = buf;
  return GST_FLOW_OK;
}

/* Live: a state change or flush ends the wait for the frame's time. */
static gboolean
gst_mcvscenesrc_unlock (GstBaseSrc * src)
{
  GstMcVolumeSceneSrc *self = GST_MCVSCENESRC (src);
  GST_OBJECT_LOCK (self);
  self->state->flushing = true;
  if (self->state->clock_id)
    gst_clock_id_unschedule (self->state->clock_id);
  GST_OBJECT_UNLOCK (self);
  return TRUE;
}

static gboolean
gst_mcvscenesrc_unlock_stop (GstBaseSrc * src)
{
  GstMcVolumeSceneSrc *self = GST_MCVSCENESRC (src);
  GST_OBJECT_LOCK (self);
  self->state->flushing = false;
  GST_OBJECT_UNLOCK (self);
  return TRUE;
}

static gboolean
gst_mcvscenesrc_query (GstBaseSrc * src, GstQuery * query)
{
  GstMcVolumeSceneSrc *self = GST_MCVSCENESRC (src);
  if (GST_QUERY_TYPE (query) == GST_QUERY_LATENCY) {
    GST_OBJECT_LOCK (self);
    const bool have = self->state->frame != nullptr;
    const GstClockTime frame = have ? frame_time (&self->state->info, 1) : 0;
    GST_OBJECT_UNLOCK (self);
    if (!have)
      return FALSE;
    /* A live frame is ready one frame duration after its timestamp. */
    const gboolean live = gst_base_src_is_live (src);
    gst_query_set_latency (query, live, live ? frame : 0, live ? frame : 0);
    return TRUE;
  }
  return GST_BASE_SRC_CLASS (gst_mcvscenesrc_parent_class)->query (src, query);
}

/* ------------------------------------------------------------ boilerplate */

static void
gst_mcvscenesrc_finalize (GObject * object)
{
  GstMcVolumeSceneSrc *self = GST_MCVSCENESRC (object);
  gst_clear_buffer (&self->state->frame);
  delete self->state;
  delete self->settings;
  G_OBJECT_CLASS (gst_mcvscenesrc_parent_class)->finalize (object);
}

static void
gst_mcvscenesrc_class_init (GstMcVolumeSceneSrcClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS (klass);
  GstBaseSrcClass *basesrc_class = GST_BASE_SRC_CLASS (klass);
  GstPushSrcClass *pushsrc_class = GST_PUSH_SRC_CLASS (klass);

  gobject_class->set_property = gst_mcvscenesrc_set_property;
  gobject_class->get_property = gst_mcvscenesrc_get_property;
  gobject_class->finalize = gst_mcvscenesrc_finalize;

  /**
   * GstMcVolumeSceneSrc:calibration:
   *
   * A one-camera calibration file (the keys of docs/CALIBRATION.md): the
   * camera rendered, its image size and its lens distortion. Takes precedence
   * over `rig` and the default rig.
   */
  props ().Add (gobject_class,
      g_param_spec_string ("calibration", "Calibration",
          "One-camera calibration file (the format of docs/CALIBRATION.md); overrides the default rig",
          NULL, MCV_PARAM_RW_READY),
      &Settings::calibration);
  /**
   * GstMcVolumeSceneSrc:rig:
   *
   * A rig calibration file; the camera rendered is its `camera_N` for
   * N = `camera`.
   */
  props ().Add (gobject_class,
      g_param_spec_string ("rig", "Rig",
          "Rig calibration file (camera_0, camera_1, ... maps); the camera is 'camera'",
          NULL, MCV_PARAM_RW_READY),
      &Settings::rig);
  /**
   * GstMcVolumeSceneSrc:camera:
   *
   * Index of the camera rendered, in `rig` or, without one, in the
   * built-in default rig (0 top, 1 east, 2 north, 3 west, 4 south). An index
   * the rig does not hold fails the state change.
   */
  props ().Add (gobject_class,
      g_param_spec_int ("camera", "Camera",
          "Camera index in 'rig', or in the built-in default rig (0 top, 1 east, 2 north, "
          "3 west, 4 south)", 0, G_MAXINT, DEFAULT_CAMERA, MCV_PARAM_RW_READY),
      &Settings::camera);
  /**
   * GstMcVolumeSceneSrc:shape:
   *
   * The solid rendered: `sphere` (`radius`), `ellipsoid` (`semi-axes`),
   * `superquadric` (`semi-axes` and `exponents`) or `mesh` (the file `mesh`).
   * Each has an exactly known volume, which the tests measure against.
   */
  props ().Add (gobject_class,
      g_param_spec_enum ("shape", "Shape", "The object's shape",
          gst_mcvscenesrc_shape_get_type (), DEFAULT_SHAPE, MCV_PARAM_RW_READY),
      &Settings::shape);
  /**
   * GstMcVolumeSceneSrc:radius:
   *
   * With shape=sphere: the radius in millimetres.
   */
  props ().Add (gobject_class,
      g_param_spec_double ("radius", "Radius", "Sphere radius (mm)",
          0.001, 10000, DEFAULT_RADIUS, MCV_PARAM_RW_READY),
      &Settings::radius);
  /**
   * GstMcVolumeSceneSrc:semi-axes:
   *
   * With shape=ellipsoid or superquadric: the semi-axes a, b, c in
   * millimetres along the object's own x, y and z axes. Three numbers;
   * anything else fails the state change.
   */
  prop_semi_axes = props ().AddCustom (gobject_class,
      gst_param_spec_array ("semi-axes", "Semi-axes",
          "Ellipsoid / superquadric semi-axes a, b, c along the object axes (mm)",
          g_param_spec_double ("semi-axis", "Semi-axis", "mm", 0.001, 10000, 30,
              MCV_PARAM_RW), MCV_PARAM_RW_READY));
  /**
   * GstMcVolumeSceneSrc:exponents:
   *
   * With shape=superquadric: the exponents e1 and e2 (0.02 to 4). 1, 1 is
   * the ellipsoid; smaller values square the solid off towards a box.
   */
  prop_exponents = props ().AddCustom (gobject_class,
      gst_param_spec_array ("exponents", "Exponents",
          "Superquadric exponents e1 (north-south), e2 (east-west), 0.02..4: 1, 1 is the "
          "ellipsoid, small values a box",
          g_param_spec_double ("exponent", "Exponent", "Superquadric exponent", 0.02, 4, 1,
              MCV_PARAM_RW), MCV_PARAM_RW_READY));
  /**
   * GstMcVolumeSceneSrc:mesh:
   *
   * With shape=mesh: a closed triangle mesh, OBJ or ASCII or binary STL,
   * in millimetres. Read once when the element starts; a file that cannot be
   * read, or a mesh that is not closed, fails the state change.
   */
  props ().Add (gobject_class,
      g_param_spec_string ("mesh", "Mesh",
          "Closed triangle mesh file for shape=mesh: OBJ, or ASCII or binary STL (mm)",
          NULL, MCV_PARAM_RW_READY),
      &Settings::mesh);
  /**
   * GstMcVolumeSceneSrc:position:
   *
   * World position x, y, z in millimetres of the object's origin. Empty
   * (the default): the object rests on the belt, its lowest point at z = 0,
   * its origin above the default rig centre (80, -50).
   */
  prop_position = props ().AddCustom (gobject_class,
      gst_param_spec_array ("position", "Position",
          "World position x, y, z of the object's origin (mm); empty: resting on the belt "
          "with its origin above the default rig centre (80, -50)",
          g_param_spec_double ("coordinate", "Coordinate", "mm", -G_MAXDOUBLE, G_MAXDOUBLE, 0,
              MCV_PARAM_RW), MCV_PARAM_RW_READY));
  /**
   * GstMcVolumeSceneSrc:orientation:
   *
   * The object's turn: yaw, roll and pitch in degrees, R = Rz(yaw)
   * Rx(roll) Ry(pitch).
   */
  prop_orientation = props ().AddCustom (gobject_class,
      gst_param_spec_array ("orientation", "Orientation",
          "Yaw, roll, pitch in degrees: R = Rz(yaw) Rx(roll) Ry(pitch)",
          g_param_spec_double ("angle", "Angle", "degrees", -G_MAXDOUBLE, G_MAXDOUBLE, 0,
              MCV_PARAM_RW), MCV_PARAM_RW_READY));
  /**
   * GstMcVolumeSceneSrc:style:
   *
   * The look of the scene: `simple` (the paper's lab: black belt, bright
   * object) or `realistic` (a dark-grey belt with black beyond it, soft
   * shadows and dark undersides, which needs silhouettesegment with a
   * background).
   */
  props ().Add (gobject_class,
      g_param_spec_enum ("style", "Style", "The look of the scene",
          gst_mcvscenesrc_style_get_type (), DEFAULT_STYLE, MCV_PARAM_RW_READY),
      &Settings::style);
  /**
   * GstMcVolumeSceneSrc:noise:
   *
   * Gaussian pixel noise added to the image: its standard deviation in
   * grey levels, drawn from `seed`.
   */
  props ().Add (gobject_class,
      g_param_spec_double ("noise", "Noise",
          "Gaussian pixel noise, standard deviation in grey levels",
          0, 255, DEFAULT_NOISE, MCV_PARAM_RW_READY),
      &Settings::noise);
  /**
   * GstMcVolumeSceneSrc:blur-sigma:
   *
   * Gaussian blur of the image (a lens slightly out of focus), its sigma in
   * pixels; 0 = none. Not a kernel size, as silhouettesegment's `blur` is.
   */
  props ().Add (gobject_class,
      g_param_spec_double ("blur-sigma", "Blur sigma",
          "Gaussian blur of the image, sigma in pixels (0 = none)",
          0, 100, DEFAULT_BLUR_SIGMA, MCV_PARAM_RW_READY),
      &Settings::blur_sigma);
  /**
   * GstMcVolumeSceneSrc:blur:
   *
   * Deprecated: use `blur-sigma`. The old name of `blur-sigma` (a sigma in
   * pixels, where silhouettesegment's `blur` is a kernel size); setting it
   * sets `blur-sigma`, reading it reads `blur-sigma`.
   */
  props ().Add (gobject_class,
      g_param_spec_double ("blur", "Blur (deprecated)",
          "Deprecated: use blur-sigma. Gaussian blur of the image, sigma in pixels (0 = none)",
          0, 100, DEFAULT_BLUR_SIGMA,
          (GParamFlags) (MCV_PARAM_RW_READY | G_PARAM_DEPRECATED)),
      &Settings::blur_sigma);
  /**
   * GstMcVolumeSceneSrc:supersample:
   *
   * Rays per pixel side: above 1 the edges are anti-aliased, as a real
   * lens renders them.
   */
  props ().Add (gobject_class,
      g_param_spec_int ("supersample", "Supersample",
          "Rays per pixel side (anti-aliased edges when > 1)",
          1, 16, DEFAULT_SUPERSAMPLE, MCV_PARAM_RW_READY),
      &Settings::supersample);
  /**
   * GstMcVolumeSceneSrc:seed:
   *
   * Seed of the pixel noise: the same seed gives the same images.
   */
  props ().Add (gobject_class,
      g_param_spec_uint64 ("seed", "Seed", "Seed of the pixel noise",
          0, G_MAXUINT64, DEFAULT_SEED, MCV_PARAM_RW_READY),
      &Settings::seed);
  /**
   * GstMcVolumeSceneSrc:output:
   *
   * What is rendered: `image` (the camera's image), `mask` (the exact
   * silhouette, 255 where the ray through the pixel centre hits the object)
   * or `background` (the empty belt, for silhouettesegment's background).
   */
  props ().Add (gobject_class,
      g_param_spec_enum ("output", "Output", "What to render",
          gst_mcvscenesrc_output_get_type (), DEFAULT_OUTPUT, MCV_PARAM_RW_READY),
      &Settings::output);
  /**
   * GstMcVolumeSceneSrc:belt-speed:
   *
   * Speed of the belt along +x in mm/s. 0: the scene is rendered once and
   * pushed for every buffer. Otherwise each frame is rendered with the objects
   * moved by speed x running time.
   */
  props ().Add (gobject_class,
      g_param_spec_double ("belt-speed", "Belt speed",
          "Speed of the belt along +x in mm/s (0: a still scene, rendered once; otherwise "
          "every frame is rendered with the objects moved by speed x time)",
          -10000, 10000, 0, MCV_PARAM_RW_READY),
      &Settings::belt_speed);
  /**
   * GstMcVolumeSceneSrc:count:
   *
   * Number of objects, one behind the other along the belt (-x), `spacing`
   * apart.
   */
  props ().Add (gobject_class,
      g_param_spec_int ("count", "Count",
          "Number of objects, one behind the other along the belt (-x), 'spacing' apart",
          1, 100, 1, MCV_PARAM_RW_READY),
      &Settings::count);
  /**
   * GstMcVolumeSceneSrc:spacing:
   *
   * Distance in millimetres between consecutive objects' origins along the
   * belt.
   */
  props ().Add (gobject_class,
      g_param_spec_double ("spacing", "Spacing",
          "Distance in mm between consecutive objects along the belt", 0, 100000, 120,
          MCV_PARAM_RW_READY),
      &Settings::spacing);
  /**
   * GstMcVolumeSceneSrc:is-live:
   *
   * Act as a live source: frames are produced in real time against the
   * clock, the first at the next multiple of the frame duration in running
   * time, so that several live sources share one frame grid.
   */
  prop_is_live = props ().AddCustom (gobject_class,
      g_param_spec_boolean ("is-live", "Is live",
          "Act as a live source (frames in real time against the clock)",
          DEFAULT_IS_LIVE, MCV_PARAM_RW_READY));

  gst_element_class_add_static_pad_template (element_class, &src_template);
  gst_element_class_set_static_metadata (element_class, "Synthetic scene source",
      "Source/Video",
      "Renders one calibrated camera's view of a synthetic object of known volume on the belt",
      "gst-mcvolume developers");

  basesrc_class->start = GST_DEBUG_FUNCPTR (gst_mcvscenesrc_start);
  basesrc_class->stop = GST_DEBUG_FUNCPTR (gst_mcvscenesrc_stop);
  basesrc_class->get_caps = GST_DEBUG_FUNCPTR (gst_mcvscenesrc_get_caps);
  basesrc_class->fixate = GST_DEBUG_FUNCPTR (gst_mcvscenesrc_fixate);
  basesrc_class->set_caps = GST_DEBUG_FUNCPTR (gst_mcvscenesrc_set_caps);
  basesrc_class->unlock = GST_DEBUG_FUNCPTR (gst_mcvscenesrc_unlock);
  basesrc_class->unlock_stop = GST_DEBUG_FUNCPTR (gst_mcvscenesrc_unlock_stop);
  basesrc_class->query = GST_DEBUG_FUNCPTR (gst_mcvscenesrc_query);
  pushsrc_class->create = GST_DEBUG_FUNCPTR (gst_mcvscenesrc_create);

  gst_type_mark_as_plugin_api (gst_mcvscenesrc_shape_get_type (), (GstPluginAPIFlags) 0);
  gst_type_mark_as_plugin_api (gst_mcvscenesrc_style_get_type (), (GstPluginAPIFlags) 0);
  gst_type_mark_as_plugin_api (gst_mcvscenesrc_output_get_type (), (GstPluginAPIFlags) 0);
}

static void
gst_mcvscenesrc_init (GstMcVolumeSceneSrc * self)
{
  self->settings = new Settings ();
  self->state = new State ();
  gst_video_info_init (&self->state->info);
  gst_base_src_set_format (GST_BASE_SRC (self), GST_FORMAT_TIME);
  gst_base_src_set_live (GST_BASE_SRC (self), DEFAULT_IS_LIVE);
}
