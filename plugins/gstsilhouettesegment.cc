// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
/* gst-mcvolume
 *
 * silhouettesegment: segments the object on the belt into a GRAY8 mask.
 */

/**
 * SECTION:element-silhouettesegment
 * @title: silhouettesegment
 *
 * Turns one camera's frames into silhouette masks (GRAY8, 255 = object,
 * 0 = belt) of the same size and framerate, for `mcvolume`.
 *
 * Without a reference it is the paper's segmentation: grey (the Y plane
 * itself for I420, NV12 and YUY2; BT.601 luma for RGB formats), Gaussian
 * blur, a global threshold (`method`: iterative, otsu, fixed), opening, then
 * closing. That needs a belt and walls darker than every part of the object.
 *
 * With an empty-belt reference (`background` = an image of the empty belt
 * from the same camera, or `learn-background` = N to average the first N
 * frames while the belt is empty) the threshold applies to a shadow-aware
 * difference instead: a luma increase over the belt, or a change of chroma
 * that a shadow (a darkening of the belt's own colour) cannot produce, in
 * units of the measured noise. The automatic threshold picks confident
 * object pixels; weaker pixels above `noise-factor` times the noise that
 * connect to them join the silhouette (dark undersides); edges sit at half
 * coverage. For YUV input the chroma comes from the U/V planes at their own
 * resolution. GRAY8 input has no chroma: there only a brightening counts
 * (with `invert`, only a darkening), since a darker pixel may be a shadow.
 *
 * With `soft-edges=true` (and a reference) the pixels along the outline
 * carry the object's coverage, 0..255, read from the anti-aliased edge
 * (the pixel's evidence as a fraction of the object's beside it); exactly
 * the pixels of the hard mask are >= 128. Interpolated at a projected point
 * and compared with one half (mcv::SubpixelView, core/subpixel.h) it
 * locates the outline between pixel centres. Off by default: a consumer
 * that counts every non-zero pixel as object would take the belt side of
 * the ramp for object.
 *
 * Every output buffer carries a #GstVideoRegionOfInterestMeta of type
 * `silhouette` with the bounding rectangle of the mask (0x0 when the mask
 * is empty) and a param structure named `silhouette`:
 *
 * - `area` (gint): object pixels
 * - `threshold` (gdouble): the threshold used (grey level, or difference
 *   level with a reference)
 * - `touches-border` (gboolean): the silhouette reaches the outermost row
 *   or column (the object is cut by the frame)
 * - `learning` (gboolean): the frame was used to learn the background and
 *   its mask is empty
 *
 * ## Example launch line
 * |[
 * gst-launch-1.0 filesrc location=egg_cam1.png ! pngdec ! videoconvert ! \
 *   silhouettesegment background=belt_cam1.png ! videoconvert ! pngenc ! \
 *   filesink location=mask_cam1.png
 * ]| Segments one camera's image of an egg against that camera's image of
 * the empty belt and writes the mask.
 *
 * |[
 * gst-launch-1.0 v4l2src device=/dev/video1 ! videoconvert ! \
 *   silhouettesegment learn-background=25 keep-largest=true ! videoconvert ! \
 *   autovideosink
 * ]| Live: learns the belt from the first 25 frames (start with it empty) and
 * shows the silhouettes.
 */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include "gstsilhouettesegment.h"

#include <gst/video/gstvideometa.h>
#include <gst/video/video.h>

#include <exception>
#include <string>

#include "gstmcvprops.h"
#include "gstmcvutil.h"
#include "segment/segmentation.h"

GST_DEBUG_CATEGORY_STATIC (gst_silhouettesegment_debug);
#define GST_CAT_DEFAULT gst_silhouettesegment_debug

#define SINK_FORMATS "{ GRAY8, RGB, BGR, RGBx, BGRx, xRGB, xBGR, RGBA, BGRA, I420, NV12, YUY2 }"


#define DEFAULT_METHOD GST_SILHOUETTE_SEGMENT_METHOD_ITERATIVE
#define DEFAULT_THRESHOLD 128.0
#define DEFAULT_BLUR 5
#define DEFAULT_OPEN 5
#define DEFAULT_CLOSE 5
#define DEFAULT_NOISE_FACTOR 4.0
#define MAX_KERNEL 101

/* Settings (under the object lock) and the streaming thread's state are
 * kept apart; transform_frame snapshots the settings once per frame. */
struct SilhouetteSettings
{
  GstMcVolumeSilhouetteSegmentMethod method = DEFAULT_METHOD;
  gdouble threshold = DEFAULT_THRESHOLD;
  gint blur = DEFAULT_BLUR;
  gint open = DEFAULT_OPEN;
  gint close = DEFAULT_CLOSE;
  gboolean keep_largest = FALSE;
  gboolean fill_holes = FALSE;
  gboolean invert = FALSE;
  gdouble noise_factor = DEFAULT_NOISE_FACTOR;
  std::string background;
  gint learn_background = 0;
  gboolean soft_edges = FALSE;
  gboolean noise_aware = FALSE;
};

/* The properties, each stored in a member of SilhouetteSettings
 * (gstmcvprops.h). */
static McvPropertyTable<SilhouetteSettings> &
props (void)
{
  static McvPropertyTable<SilhouetteSettings> table;
  return table;
}

struct _GstMcVolumeSilhouetteSegment
{
  GstVideoFilter parent;

  SilhouetteSettings *settings;   /* GST_OBJECT_LOCK */
  mcv::Segmenter *segmenter;      /* streaming thread (and start/stop) */
  std::string *loaded_background; /* file the segmenter's reference came from */
};

GType
gst_silhouette_segment_method_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_SILHOUETTE_SEGMENT_METHOD_ITERATIVE,
        "Iterative (isodata) threshold of Gonzalez & Woods", "iterative"},
    {GST_SILHOUETTE_SEGMENT_METHOD_OTSU, "Otsu's threshold", "otsu"},
    {GST_SILHOUETTE_SEGMENT_METHOD_FIXED, "The threshold property", "fixed"},
    {0, NULL, NULL},
  };
  return mcv_enum_type_once (&type, "GstMcVolumeSilhouetteSegmentMethod", values);
}

#define gst_silhouettesegment_parent_class parent_class
G_DEFINE_TYPE_WITH_CODE (GstMcVolumeSilhouetteSegment, gst_silhouettesegment, GST_TYPE_VIDEO_FILTER,
    GST_DEBUG_CATEGORY_INIT (gst_silhouettesegment_debug, "silhouettesegment", 0,
        "silhouette segmentation"));
GST_ELEMENT_REGISTER_DEFINE (silhouettesegment, "silhouettesegment", GST_RANK_NONE,
    GST_TYPE_SILHOUETTESEGMENT);

static GstStaticPadTemplate sink_template = GST_STATIC_PAD_TEMPLATE ("sink",
    GST_PAD_SINK, GST_PAD_ALWAYS,
    GST_STATIC_CAPS (GST_VIDEO_CAPS_MAKE (SINK_FORMATS)));

static GstStaticPadTemplate src_template = GST_STATIC_PAD_TEMPLATE ("src",
    GST_PAD_SRC, GST_PAD_ALWAYS,
    GST_STATIC_CAPS (GST_VIDEO_CAPS_MAKE ("GRAY8")));

static void
gst_silhouettesegment_set_property (GObject * object, guint prop_id,
    const GValue * value, GParamSpec * pspec)
{
  props ().SetProperty (object, *GST_SILHOUETTESEGMENT (object)->settings, prop_id, value, pspec);
}

static void
gst_silhouettesegment_get_property (GObject * object, guint prop_id,
    GValue * value, GParamSpec * pspec)
{
  props ().GetProperty (object, *GST_SILHOUETTESEGMENT (object)->settings, prop_id, value, pspec);
}

/* Loads the reference (or arms learning) for the stream about to start; an
 * unreadable file fails the state change. */
static gboolean
gst_silhouettesegment_start (GstBaseTransform * trans)
{
  GstMcVolumeSilhouetteSegment *self = GST_SILHOUETTESEGMENT (trans);

  GST_OBJECT_LOCK (self);
  const std::string path = self->settings->background;
  const gint learn = self->settings->learn_background;
  GST_OBJECT_UNLOCK (self);

  self->segmenter->ClearBackground ();
  self->loaded_background->clear ();
  if (!path.empty ()) {
    try {
      self->segmenter->LoadBackground (path);
      *self->loaded_background = path;
      GST_INFO_OBJECT (self, "empty-belt reference %s (%dx%d)", path.c_str (),
          self->segmenter->background_size ().width,
          self->segmenter->background_size ().height);
    }
    catch (const std::exception & e) {
      /* lib's reason names the file and what is wrong with it. */
      std::string why = e.what ();
      if (!why.empty ())
        why[0] = g_ascii_toupper (why[0]);
      GST_ELEMENT_ERROR (self, RESOURCE, OPEN_READ, ("%s", why.c_str ()),
          ("set background= to an image of the empty belt from this camera"));
      return FALSE;
    }
  }
  if (learn > 0) {
    /* Learning replaces a file reference once it completes. */
    self->segmenter->LearnBackground (learn);
    GST_INFO_OBJECT (self, "learning the background from the first %d frames", learn);
  }
  return TRUE;
}

static gboolean
gst_silhouettesegment_stop (GstBaseTransform * trans)
{
  GstMcVolumeSilhouetteSegment *self = GST_SILHOUETTESEGMENT (trans);
  self->segmenter->ClearBackground ();
  self->loaded_background->clear ();
  return TRUE;
}

/* Width, height, framerate and pixel-aspect-ratio carry over; the format
 * becomes GRAY8 downstream, and any of ours upstream. */
static GstCaps *
gst_silhouettesegment_transform_caps (GstBaseTransform * trans, GstPadDirection direction,
    GstCaps * caps, GstCaps * filter)
{
  GstCaps *result = gst_caps_new_empty ();
  GValue formats = G_VALUE_INIT;

  if (direction == GST_PAD_SINK) {
    g_value_init (&formats, G_TYPE_STRING);
    g_value_set_string (&formats, "GRAY8");
  } else {
    /* Every input format is accepted, in order of preference: with an
     * empty-belt reference colour comes first (a darker pixel of the
     * object is told from a shadow by its chroma, which GRAY8 lacks), and
     * full-resolution chroma before subsampled; without one the paper's
     * grey threshold needs only luma, so GRAY8 and the Y-plane formats
     * come first. */
    GST_OBJECT_LOCK (trans);
    const gboolean reference = !GST_SILHOUETTESEGMENT (trans)->settings->background.empty ()
        || GST_SILHOUETTESEGMENT (trans)->settings->learn_background > 0;
    GST_OBJECT_UNLOCK (trans);
    static const char *const colour_first[] = { "BGRx", "RGBx", "xRGB", "xBGR", "BGRA",
      "RGBA", "BGR", "RGB", "I420", "NV12", "YUY2", "GRAY8", NULL };
    static const char *const grey_first[] = { "GRAY8", "I420", "NV12", "YUY2", "BGRx",
      "RGBx", "xRGB", "xBGR", "BGRA", "RGBA", "BGR", "RGB", NULL };
    g_value_init (&formats, GST_TYPE_LIST);
    for (const char *const *f = reference ? colour_first : grey_first; *f; f++) {
      GValue v = G_VALUE_INIT;
      g_value_init (&v, G_TYPE_STRING);
      g_value_set_string (&v, *f);
      gst_value_list_append_and_take_value (&formats, &v);
    }
  }

  const guint n = gst_caps_get_size (caps);
  for (guint i = 0; i < n; i++) {
    GstCapsFeatures *features = gst_caps_get_features (caps, i);
    if (features && !gst_caps_features_is_any (features)
        && !gst_caps_features_is_equal (features, GST_CAPS_FEATURES_MEMORY_SYSTEM_MEMORY))
      continue;
    GstStructure *s = gst_structure_copy (gst_caps_get_structure (caps, i));
    gst_structure_remove_fields (s, "format", "colorimetry", "chroma-site", NULL);
    gst_structure_set_value (s, "format", &formats);
    result = gst_caps_merge_structure (result, s);
  }
  g_value_unset (&formats);

  if (filter) {
    GstCaps *tmp = gst_caps_intersect_full (filter, result, GST_CAPS_INTERSECT_FIRST);
    gst_caps_unref (result);
    result = tmp;
  }
  GST_DEBUG_OBJECT (trans, "%s %" GST_PTR_FORMAT " -> %" GST_PTR_FORMAT,
      direction == GST_PAD_SINK ? "downstream" : "upstream", caps, result);
  return result;
}

/* With a reference, upstream is asked for colour before grey. GstBaseTransform
 * puts the passthrough caps (GRAY8, as downstream has it) first in its answer
 * to a caps query, which would make a source that offers GRAY8 deliver grey
 * frames, where a dark object cannot be told from a shadow: colour
 * structures are moved ahead of it. */
static gboolean
gst_silhouettesegment_query (GstBaseTransform * trans, GstPadDirection direction,
    GstQuery * query)
{
  if (!GST_BASE_TRANSFORM_CLASS (parent_class)->query (trans, direction, query))
    return FALSE;
  if (direction != GST_PAD_SINK || GST_QUERY_TYPE (query) != GST_QUERY_CAPS)
    return TRUE;
  GST_OBJECT_LOCK (trans);
  const gboolean reference = !GST_SILHOUETTESEGMENT (trans)->settings->background.empty ()
      || GST_SILHOUETTESEGMENT (trans)->settings->learn_background > 0;
  GST_OBJECT_UNLOCK (trans);
  if (!reference)
    return TRUE;
  GstCaps *caps = NULL;
  gst_query_parse_caps_result (query, &caps);
  if (!caps || gst_caps_is_any (caps) || gst_caps_is_empty (caps))
    return TRUE;
  GstCaps *colour = gst_caps_from_string ("video/x-raw, format=(string){ BGRx, RGBx, xRGB, "
      "xBGR, BGRA, RGBA, BGR, RGB, I420, NV12, YUY2 }");
  GstCaps *first = gst_caps_intersect_full (caps, colour, GST_CAPS_INTERSECT_FIRST);
  gst_caps_unref (colour);
  GstCaps *ordered = gst_caps_merge (first, gst_caps_ref (caps));
  gst_query_set_caps_result (query, ordered);
  gst_caps_unref (ordered);
  return TRUE;
}

/* Fixes the other side to the nearest size and rate of this side. */
static GstCaps *
gst_silhouettesegment_fixate_caps (GstBaseTransform * trans, GstPadDirection direction,
    GstCaps * caps, GstCaps * othercaps)
{
  othercaps = gst_caps_truncate (gst_caps_make_writable (othercaps));
  GstStructure *from = gst_caps_get_structure (caps, 0);
  GstStructure *to = gst_caps_get_structure (othercaps, 0);
  gint value;
  gint num, den;

  if (gst_structure_get_int (from, "width", &value))
    gst_structure_fixate_field_nearest_int (to, "width", value);
  if (gst_structure_get_int (from, "height", &value))
    gst_structure_fixate_field_nearest_int (to, "height", value);
  if (gst_structure_get_fraction (from, "framerate", &num, &den))
    gst_structure_fixate_field_nearest_fraction (to, "framerate", num, den);
  if (gst_structure_get_fraction (from, "pixel-aspect-ratio", &num, &den)
      && gst_structure_has_field (to, "pixel-aspect-ratio"))
    gst_structure_fixate_field_nearest_fraction (to, "pixel-aspect-ratio", num, den);
  GST_DEBUG_OBJECT (trans, "fixated %s side to %" GST_PTR_FORMAT,
      direction == GST_PAD_SINK ? "src" : "sink", othercaps);
  return gst_caps_fixate (othercaps);
}

static gboolean
gst_silhouettesegment_set_info (GstVideoFilter * filter, GstCaps * incaps,
    GstVideoInfo * in_info, GstCaps * outcaps, GstVideoInfo * out_info)
{
  GstMcVolumeSilhouetteSegment *self = GST_SILHOUETTESEGMENT (filter);
  mcv::PixelFormat format;

  if (!mcv::PixelFormatFromString (GST_VIDEO_INFO_NAME (in_info), &format)) {
    GST_ELEMENT_ERROR (self, STREAM, FORMAT, (NULL),
        ("unsupported input format %s", GST_VIDEO_INFO_NAME (in_info)));
    return FALSE;
  }
  if (GST_VIDEO_INFO_WIDTH (in_info) != GST_VIDEO_INFO_WIDTH (out_info)
      || GST_VIDEO_INFO_HEIGHT (in_info) != GST_VIDEO_INFO_HEIGHT (out_info)) {
    GST_ELEMENT_ERROR (self, CORE, NEGOTIATION, (NULL),
        ("the mask must have the frame's size: %" GST_PTR_FORMAT " -> %" GST_PTR_FORMAT,
            incaps, outcaps));
    return FALSE;
  }
  const cv::Size reference = self->segmenter->background_size ();
  if (!self->segmenter->learning () && !reference.empty ()
      && (reference.width != GST_VIDEO_INFO_WIDTH (in_info)
          || reference.height != GST_VIDEO_INFO_HEIGHT (in_info))) {
    GST_ELEMENT_ERROR (self, STREAM, FORMAT,
        ("The background image \"%s\" is %dx%d but the camera's frames are %dx%d.",
            self->loaded_background->c_str (), reference.width, reference.height,
            GST_VIDEO_INFO_WIDTH (in_info), GST_VIDEO_INFO_HEIGHT (in_info)), (NULL));
    return FALSE;
  }
  /* Grey frames against a reference: a darker pixel may be a shadow, so
   * only a brightening counts, and a dark underside is lost. Allowed (a grey
   * camera over a dark belt is fine), but never silently. */
  if (format == mcv::PixelFormat::kGray8 && (self->segmenter->learning () || !reference.empty ())) {
    GST_ELEMENT_WARNING (self, STREAM, FORMAT,
        ("Grey input with an empty-belt reference: without colour a darker pixel may be a "
            "shadow, so only pixels %s than the belt count as object (dark undersides are "
            "lost); give the element colour frames.", self->segmenter->params ().invert ?
            "darker" : "brighter"),
        ("input format GRAY8 on %s with background or learn-background set",
            GST_OBJECT_NAME (self)));
  }
  GST_DEBUG_OBJECT (self, "segmenting %s %dx%d", GST_VIDEO_INFO_NAME (in_info),
      GST_VIDEO_INFO_WIDTH (in_info), GST_VIDEO_INFO_HEIGHT (in_info));
  return TRUE;
}

static mcv::ImageView
image_view_from_frame (const GstVideoFrame * frame)
{
  mcv::ImageView view;
  /* set_info accepted only formats the segmenter knows. */
  mcv::PixelFormatFromString (GST_VIDEO_INFO_NAME (&frame->info), &view.format);
  view.width = GST_VIDEO_FRAME_WIDTH (frame);
  view.height = GST_VIDEO_FRAME_HEIGHT (frame);
  const guint planes = GST_VIDEO_FRAME_N_PLANES (frame);
  for (guint i = 0; i < planes && i < 3; i++) {
    view.planes[i] = static_cast < const uint8_t *>(GST_VIDEO_FRAME_PLANE_DATA (frame, i));
    view.strides[i] = GST_VIDEO_FRAME_PLANE_STRIDE (frame, i);
  }
  const GstVideoColorimetry & c = frame->info.colorimetry;
  view.yuv_matrix = c.matrix == GST_VIDEO_COLOR_MATRIX_BT709 ?
      mcv::YuvMatrix::kBT709 : mcv::YuvMatrix::kBT601;
  view.yuv_full_range = c.range == GST_VIDEO_COLOR_RANGE_0_255;
  return view;
}

static GstFlowReturn
gst_silhouettesegment_transform_frame (GstVideoFilter * filter, GstVideoFrame * inframe,
    GstVideoFrame * outframe)
{
  GstMcVolumeSilhouetteSegment *self = GST_SILHOUETTESEGMENT (filter);

  GST_OBJECT_LOCK (self);
  const SilhouetteSettings s = *self->settings;
  GST_OBJECT_UNLOCK (self);

  mcv::SegmentParams params;
  switch (s.method) {
    case GST_SILHOUETTE_SEGMENT_METHOD_OTSU:
      params.method = mcv::ThresholdMethod::kOtsu;
      break;
    case GST_SILHOUETTE_SEGMENT_METHOD_FIXED:
      params.method = mcv::ThresholdMethod::kFixed;
      break;
    default:
      params.method = mcv::ThresholdMethod::kIterative;
      break;
  }
  params.threshold = s.threshold;
  params.blur = s.blur;
  params.open = s.open;
  params.close = s.close;
  params.keep_largest = s.keep_largest;
  params.fill_holes = s.fill_holes;
  params.invert = s.invert;
  params.noise_factor = s.noise_factor;
  params.soft_edges = s.soft_edges;
  params.noise_aware = s.noise_aware;
  self->segmenter->set_params (params);

  const bool learning = self->segmenter->learning ();
  /* The mask is written straight into the output buffer. */
  cv::Mat out (GST_VIDEO_FRAME_HEIGHT (outframe), GST_VIDEO_FRAME_WIDTH (outframe), CV_8UC1,
      GST_VIDEO_FRAME_PLANE_DATA (outframe, 0), GST_VIDEO_FRAME_PLANE_STRIDE (outframe, 0));
  mcv::SegmentResult result;
  try {
    result = self->segmenter->Segment (image_view_from_frame (inframe), &out);
  }
  catch (const std::exception & e) {
    GST_ELEMENT_ERROR (self, STREAM, FAILED, ("Cannot segment the frame."), ("%s", e.what ()));
    return GST_FLOW_ERROR;
  }

  GstVideoRegionOfInterestMeta *roi =
      gst_buffer_add_video_region_of_interest_meta (outframe->buffer, "silhouette",
      result.bbox.x, result.bbox.y, result.bbox.width, result.bbox.height);
  gst_video_region_of_interest_meta_add_param (roi, gst_structure_new ("silhouette",
          "area", G_TYPE_INT, result.area,
          "threshold", G_TYPE_DOUBLE, result.threshold,
          "touches-border", G_TYPE_BOOLEAN, (gboolean) result.touches_border,
          "learning", G_TYPE_BOOLEAN, (gboolean) learning, NULL));
  GST_LOG_OBJECT (self, "area %d bbox %dx%d+%d+%d threshold %.2f%s", result.area,
      result.bbox.width, result.bbox.height, result.bbox.x, result.bbox.y, result.threshold,
      result.touches_border ? " (touches the border)" : "");
  return GST_FLOW_OK;
}

static void
gst_silhouettesegment_finalize (GObject * object)
{
  GstMcVolumeSilhouetteSegment *self = GST_SILHOUETTESEGMENT (object);
  delete self->settings;
  delete self->segmenter;
  delete self->loaded_background;
  G_OBJECT_CLASS (parent_class)->finalize (object);
}

static void
gst_silhouettesegment_class_init (GstMcVolumeSilhouetteSegmentClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS (klass);
  GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS (klass);
  GstVideoFilterClass *filter_class = GST_VIDEO_FILTER_CLASS (klass);

  gobject_class->set_property = gst_silhouettesegment_set_property;
  gobject_class->get_property = gst_silhouettesegment_get_property;
  gobject_class->finalize = gst_silhouettesegment_finalize;

  /**
   * GstMcVolumeSilhouetteSegment:method:
   *
   * How the global threshold is chosen, per frame: `iterative` (the
   * isodata threshold, the paper's), `otsu`, or `fixed` (the `threshold`
   * property). With a background it is chosen on the difference image.
   */
  props ().Add (gobject_class,
      g_param_spec_enum ("method", "Method", "How the threshold is chosen",
          GST_TYPE_SILHOUETTE_SEGMENT_METHOD, DEFAULT_METHOD, MCV_PARAM_RW_PLAYING),
      &SilhouetteSettings::method);
  /**
   * GstMcVolumeSilhouetteSegment:threshold:
   *
   * With method=fixed: the grey level (or, with a background, the level of
   * the difference image) above which a pixel is object.
   */
  props ().Add (gobject_class,
      g_param_spec_double ("threshold", "Threshold",
          "Level for method=fixed: grey level, or difference level with a background "
          "(pixels above it are object)", 0.0, 255.0, DEFAULT_THRESHOLD, MCV_PARAM_RW_PLAYING),
      &SilhouetteSettings::threshold);
  /**
   * GstMcVolumeSilhouetteSegment:blur:
   *
   * Size in pixels of the Gaussian kernel applied before the threshold; 0
   * turns it off, even sizes are rounded up to the next odd one.
   */
  props ().Add (gobject_class,
      g_param_spec_int ("blur", "Blur", "Gaussian kernel size in px (0 = off; even sizes round up)",
          0, MAX_KERNEL, DEFAULT_BLUR, MCV_PARAM_RW_PLAYING),
      &SilhouetteSettings::blur);
  /**
   * GstMcVolumeSilhouetteSegment:open:
   *
   * Size in pixels of the elliptical opening applied to the mask: removes
   * specks smaller than the kernel. 0 turns it off.
   */
  props ().Add (gobject_class,
      g_param_spec_int ("open", "Open",
          "Elliptical opening kernel size in px (removes specks; 0 = off)",
          0, MAX_KERNEL, DEFAULT_OPEN, MCV_PARAM_RW_PLAYING),
      &SilhouetteSettings::open);
  /**
   * GstMcVolumeSilhouetteSegment:close:
   *
   * Size in pixels of the elliptical closing applied after the opening:
   * fills pinholes and cracks narrower than the kernel. 0 turns it off.
   */
  props ().Add (gobject_class,
      g_param_spec_int ("close", "Close",
          "Elliptical closing kernel size in px (fills pinholes; 0 = off)",
          0, MAX_KERNEL, DEFAULT_CLOSE, MCV_PARAM_RW_PLAYING),
      &SilhouetteSettings::close);
  /**
   * GstMcVolumeSilhouetteSegment:keep-largest:
   *
   * Keep only the largest connected silhouette of each frame (one object
   * in view; crumbs and reflections elsewhere are dropped).
   */
  props ().Add (gobject_class,
      g_param_spec_boolean ("keep-largest", "Keep largest",
          "Keep only the largest connected silhouette", FALSE, MCV_PARAM_RW_PLAYING),
      &SilhouetteSettings::keep_largest);
  /**
   * GstMcVolumeSilhouetteSegment:fill-holes:
   *
   * Fill the regions of belt that the silhouette encloses, so that the mask
   * has no holes.
   */
  props ().Add (gobject_class,
      g_param_spec_boolean ("fill-holes", "Fill holes",
          "Fill belt regions enclosed by the silhouette", FALSE, MCV_PARAM_RW_PLAYING),
      &SilhouetteSettings::fill_holes);
  /**
   * GstMcVolumeSilhouetteSegment:invert:
   *
   * The object is darker than the belt: the grey threshold keeps the
   * pixels below it, and with a background on GRAY8 input a darkening counts
   * instead of a brightening. No effect on colour input with a background,
   * where chroma decides.
   */
  props ().Add (gobject_class,
      g_param_spec_boolean ("invert", "Invert",
          "Object darker than the belt (grey threshold, or GRAY8 input with a background; "
          "no effect on colour input with a background)",
          FALSE, MCV_PARAM_RW_PLAYING),
      &SilhouetteSettings::invert);
  /**
   * GstMcVolumeSilhouetteSegment:noise-factor:
   *
   * With a background: pixels whose difference exceeds this many times
   * the measured noise, and that connect to confident object pixels, join the
   * silhouette (hysteresis; keeps dark undersides and soft edges).
   */
  props ().Add (gobject_class,
      g_param_spec_double ("noise-factor", "Noise factor",
          "With a background: weak (hysteresis) level in multiples of the measured noise",
          1.0, 100.0, DEFAULT_NOISE_FACTOR, MCV_PARAM_RW_PLAYING),
      &SilhouetteSettings::noise_factor);
  /**
   * GstMcVolumeSilhouetteSegment:background:
   *
   * An image of the empty belt from this camera (any format OpenCV
   * reads), the size of the frames. When set, the threshold applies to the
   * shadow-aware difference against it. Read when the element starts: a file
   * that cannot be read fails the state change with an error naming it and why.
   */
  props ().Add (gobject_class,
      g_param_spec_string ("background", "Background",
          "Image of the empty belt from this camera (PNG, JPEG, ...); when set the threshold "
          "applies to the shadow-aware difference against it", NULL, MCV_PARAM_RW_READY),
      &SilhouetteSettings::background);
  /**
   * GstMcVolumeSilhouetteSegment:learn-background:
   *
   * Average the first N frames as the empty-belt reference (start with
   * the belt empty); their masks are empty and flagged `learning`. Once
   * learned it replaces `background`. 0 turns learning off.
   */
  props ().Add (gobject_class,
      g_param_spec_int ("learn-background", "Learn background",
          "Learn the empty belt from the first N frames (their masks are empty; 0 = off; "
          "replaces background= once learned)", 0, G_MAXINT, 0, MCV_PARAM_RW_READY),
      &SilhouetteSettings::learn_background);
  /**
   * GstMcVolumeSilhouetteSegment:soft-edges:
   *
   * With a background: the pixels along the outline carry the object's
   * coverage 0..255 from the anti-aliased edge (>= 128 are exactly the hard
   * mask's pixels), for mcvolume soft-masks=true. Off: masks are 0/255, for
   * consumers that count any non-zero pixel as object.
   */
  props ().Add (gobject_class,
      g_param_spec_boolean ("soft-edges", "Soft edges",
          "With a background: pixels along the outline carry the object's coverage 0..255 "
          "(from the anti-aliased edge; >= 128 is inside, exactly the hard mask) for a "
          "sub-pixel point test; off: 0/255 (consumers that count any non-zero pixel as "
          "object need it off)", FALSE, MCV_PARAM_RW_PLAYING),
      &SilhouetteSettings::soft_edges);
  /**
   * GstSilhouetteSegment:noise-aware:
   *
   * With a background: when the frame is noisier than clean 8-bit images,
   * the weak (hysteresis) decision is also taken on the evidence denoised
   * at a scale chosen from the measured noise, so that noise does not
   * erode weak parts (dark undersides). Frames at the clean noise level
   * give the same masks as with it off.
   */
  props ().Add (gobject_class,
      g_param_spec_boolean ("noise-aware", "Noise aware",
          "With a background: on noisy frames also take the weak decision on the evidence "
          "denoised at a scale chosen from the measured noise (keeps dark undersides under "
          "sensor noise; clean frames give the same masks)", FALSE, MCV_PARAM_RW_PLAYING),
      &SilhouetteSettings::noise_aware);

  gst_element_class_set_static_metadata (element_class, "Silhouette segmentation",
      "Filter/Analyzer/Video",
      "Segments the object on the belt into a GRAY8 silhouette mask, by a global threshold "
      "or a shadow-aware difference against the empty belt", "gst-mcvolume developers");
  gst_element_class_add_static_pad_template (element_class, &sink_template);
  gst_element_class_add_static_pad_template (element_class, &src_template);

  trans_class->start = GST_DEBUG_FUNCPTR (gst_silhouettesegment_start);
  trans_class->stop = GST_DEBUG_FUNCPTR (gst_silhouettesegment_stop);
  trans_class->transform_caps = GST_DEBUG_FUNCPTR (gst_silhouettesegment_transform_caps);
  trans_class->fixate_caps = GST_DEBUG_FUNCPTR (gst_silhouettesegment_fixate_caps);
  trans_class->query = GST_DEBUG_FUNCPTR (gst_silhouettesegment_query);
  filter_class->set_info = GST_DEBUG_FUNCPTR (gst_silhouettesegment_set_info);
  filter_class->transform_frame = GST_DEBUG_FUNCPTR (gst_silhouettesegment_transform_frame);

  gst_type_mark_as_plugin_api (GST_TYPE_SILHOUETTE_SEGMENT_METHOD, (GstPluginAPIFlags) 0);
}

static void
gst_silhouettesegment_init (GstMcVolumeSilhouetteSegment * self)
{
  self->settings = new SilhouetteSettings ();
  self->segmenter = new mcv::Segmenter ();
  self->loaded_background = new std::string ();
  /* Every frame is a view of a measurement: a late frame is still needed
   * (mcvolume matches sets by running time), so QoS must not drop it. */
  gst_base_transform_set_qos_enabled (GST_BASE_TRANSFORM (self), FALSE);
}
