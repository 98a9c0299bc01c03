// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
/* gst-mcvolume
 *
 * mcvolume's sink pad (gstmcvolumepad.h): its properties, the camera it
 * resolves at start and the caps it accepts.
 */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include "gstmcvolumepad.h"
#include "gstmcvprops.h"
#include "gstmcvutil.h"

#include "core/calibration.h"

#include <string>
#include <vector>

GST_DEBUG_CATEGORY_EXTERN (gst_mcvolume_debug);
#define GST_CAT_DEFAULT gst_mcvolume_debug

/* The most bytes one view's sub-pixel mask may take (soft-masks, subpixel). */
#define MCV_MAX_SUBPIXEL_MASK_BYTES (G_GUINT64_CONSTANT (256) << 20)

GType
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

/* -------------------------------------------------------------------- pad */

G_DEFINE_TYPE (GstMcVolumePad, gst_mcvolume_pad, GST_TYPE_AGGREGATOR_PAD);

/* The pad's properties, each stored in its member of the pad
 * (gstmcvprops.h). */
static McvPropertyTable<GstMcVolumePad> &
props (void)
{
  static McvPropertyTable<GstMcVolumePad> table;
  return table;
}

static void
gst_mcvolume_pad_set_property (GObject * object, guint prop_id,
    const GValue * value, GParamSpec * pspec)
{
  props ().SetProperty (object, *GST_MCVOLUME_PAD (object), prop_id, value, pspec);
}

static void
gst_mcvolume_pad_get_property (GObject * object, guint prop_id, GValue * value,
    GParamSpec * pspec)
{
  props ().GetProperty (object, *GST_MCVOLUME_PAD (object), prop_id, value, pspec);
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

  /**
   * GstMcVolumePad:calibration:
   *
   * This camera's calibration file (YAML, XML or JSON; the keys of
   * docs/CALIBRATION.md). It takes precedence over the element's `rig` for
   * this pad. Read when the element starts: an unreadable file, a
   * missing key or a bad matrix fails the state change with an error naming
   * the pad, the file and the key.
   */
  props ().Add (gobject_class,
      g_param_spec_string ("calibration", "Calibration",
          "Path of this camera's calibration file (OpenCV FileStorage YAML or XML, "
          "the keys of docs/CALIBRATION.md); overrides the element's rig for this pad", NULL,
          MCV_PARAM_RW_READY),
      &GstMcVolumePad::calibration);
  /**
   * GstMcVolumePad:camera-matrix:
   *
   * Inline intrinsics, used when the pad has no calibration file (they then
   * take precedence over the element's rig): the 3x3 camera matrix K
   * (pixels), row-major. The image size is taken from the caps.
   */
  props ().Add (gobject_class,
      array_param ("camera-matrix", "Camera matrix",
          "Inline camera matrix K: 9 doubles, row-major (used when no "
          "calibration file is given; the image size comes from the caps)"),
      &GstMcVolumePad::camera_matrix);
  /**
   * GstMcVolumePad:distortion:
   *
   * Inline lens distortion coefficients in OpenCV's model (k1 k2 p1 p2
   * [k3 [k4 k5 k6 [s1 s2 s3 s4 [tx ty]]]]): 0, 4, 5, 8, 12 or 14 values.
   */
  props ().Add (gobject_class,
      array_param ("distortion", "Distortion",
          "Inline distortion coefficients, OpenCV's model: 0, 4, 5, 8, 12 or 14 doubles"),
      &GstMcVolumePad::distortion);
  /**
   * GstMcVolumePad:rotation:
   *
   * Inline extrinsics: the 3x3 rotation from the world frame (on the
   * belt, z up) to this camera's frame, row-major.
   */
  props ().Add (gobject_class,
      array_param ("rotation", "Rotation",
          "Inline rotation world to camera: 9 doubles, row-major"),
      &GstMcVolumePad::rotation);
  /**
   * GstMcVolumePad:translation:
   *
   * Inline extrinsics: the translation from the world frame to this
   * camera's frame, in millimetres (x_cam = R x_world + t).
   */
  props ().Add (gobject_class,
      array_param ("translation", "Translation",
          "Inline translation world to camera: 3 doubles, mm"),
      &GstMcVolumePad::translation);
  /**
   * GstMcVolumePad:role:
   *
   * Whether this camera is the one above the belt (`top`), one beside it
   * (`side`), or decided from its viewing direction (`auto`). bounds=paper
   * takes the belt rectangle from the top view; trigger=per-object finds the
   * objects in it.
   */
  props ().Add (gobject_class,
      g_param_spec_enum ("role", "Role",
          "Whether this camera is the top view (used by bounds=paper)",
          gst_mcvolume_role_get_type (), GST_MCVOLUME_ROLE_AUTO, MCV_PARAM_RW_READY),
      &GstMcVolumePad::role);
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

gint
gst_mcvolume_pad_index (GstPad * pad)
{
  const gchar *name = GST_OBJECT_NAME (pad);
  guint64 n;
  if (!g_str_has_prefix (name, "sink_") ||
      !g_ascii_string_to_unsigned (name + 5, 10, 0, G_MAXINT, &n, NULL))
    return -1;
  return (gint) n;
}

gboolean
gst_mcvolume_pad_is_top (GstMcVolumePad * pad)
{
  GST_OBJECT_LOCK (pad);
  const gboolean top = pad->role == GST_MCVOLUME_ROLE_TOP;
  GST_OBJECT_UNLOCK (pad);
  return top;
}

gboolean
gst_mcvolume_pad_resolve_camera (GstMcVolumePad * pad, GstElement * element,
    const std::vector<mcv::Camera> &rig, const std::string &rig_file)
{
  GstElement *self = element;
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
    const gint n = gst_mcvolume_pad_index (GST_PAD (pad));
    if (!rig.empty () && n >= 0 && n < (gint) rig.size ()) {
      ps->camera = rig[n];
      ps->camera_from_file = true;
      ps->have_camera = true;
      ps->source = rig_file + ": camera_" + std::to_string (n);
    } else if (!rig.empty ()) {
      GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
          ("Pad %s has no calibration: rig file '%s' holds %u cameras (camera_0 .. "
              "camera_%u)", pad_name, rig_file.c_str (), (guint) rig.size (),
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
  return TRUE;
}

/* ------------------------------------------------------------------- caps */

gboolean
gst_mcvolume_pad_take_caps (GstMcVolumePad * pad, GstElement * element, GstCaps * caps,
    gboolean soft, guint subpixel)
{
  GstElement *self = element;
  GstVideoInfo info;
  if (!gst_video_info_from_caps (&info, caps)
      || GST_VIDEO_INFO_FORMAT (&info) != GST_VIDEO_FORMAT_GRAY8) {
    GST_ELEMENT_ERROR (self, STREAM, FORMAT,
        ("Pad %s: expects GRAY8 silhouette masks", GST_OBJECT_NAME (pad)),
        ("caps %" GST_PTR_FORMAT, caps));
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
      return FALSE;
    }
    ps->have_camera = true;
  }
  const guint64 f = subpixel;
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
    return FALSE;
  }
  ps->info = info;
  ps->have_info = true;
  return TRUE;
}
