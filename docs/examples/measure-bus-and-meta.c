/* SPDX-License-Identifier: LGPL-2.1-or-later
 * Copyright (C) 2026 gst-mcvolume developers */
/* measure-bus-and-meta: embeds the five-camera synthetic pipeline in a C
 * program and reads every measurement twice, from the bus (the `mcvolume`
 * element message) and from the GstMcVolumeMeta on mcvolume's output buffers
 * (a pad probe), prints both, and exits non-zero if they disagree.
 *
 *   measure-bus-and-meta [RIG [FRAMES [POINTS]]]
 *
 * RIG defaults to calibration/rig/default-rig.yml (run from the source
 * tree), FRAMES to 3, POINTS to 100000.
 *
 * Build outside the source tree, after `meson install`:
 *
 *   cc measure-bus-and-meta.c -o measure-bus-and-meta \
 *     $(pkg-config --cflags --libs gstreamer-1.0 gstmcvolumemeta-1.0)
 */
#include <gst/gst.h>
/* pkg-config gstmcvolumemeta-1.0 puts <includedir>/gstreamer-1.0 on the
 * include path, as gstreamer-1.0 does for <gst/gst.h> (the build tree's
 * dependency gives the folder holding gst/mcvolume/ the same way). */
#include <gst/mcvolume/gstmcvolumemeta.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* One measurement as read from either place. */
typedef struct
{
  gdouble volume, stderr_, raw_volume, box_volume, mass;
  guint64 points, hits;
  gdouble box[6];
  guint views;
  gboolean complete;
  gint64 object_id;
  guint64 pts, running_time;
} Measurement;

static GMutex lock;
static GArray *from_meta;       /* Measurement, filled by the probe */

/* On every buffer that reaches the sink: copy its meta. Runs in the
 * streaming thread, hence the lock. */
static GstPadProbeReturn
on_buffer (GstPad * pad, GstPadProbeInfo * info, gpointer user_data)
{
  GstBuffer *buffer = GST_PAD_PROBE_INFO_BUFFER (info);
  GstMcVolumeMeta *meta = gst_buffer_get_mcvolume_meta (buffer);
  Measurement m;
  (void) pad;
  (void) user_data;
  if (meta == NULL)
    return GST_PAD_PROBE_OK;
  m.volume = meta->volume;
  m.stderr_ = meta->stderr_;
  m.raw_volume = meta->raw_volume;
  m.box_volume = meta->box_volume;
  m.mass = meta->mass;
  m.points = meta->points;
  m.hits = meta->hits;
  memcpy (m.box, meta->box, sizeof m.box);
  m.views = meta->views;
  m.complete = meta->complete;
  m.object_id = meta->object_id;
  m.pts = meta->pts;
  m.running_time = meta->running_time;
  g_mutex_lock (&lock);
  g_array_append_val (from_meta, m);
  g_mutex_unlock (&lock);
  return GST_PAD_PROBE_OK;
}

/* The `mcvolume` element message's fields (docs/RECORD.md). */
static gboolean
parse_message (const GstStructure * s, Measurement * m)
{
  const GValue *box = gst_structure_get_value (s, "box");
  guint i;
  memset (m, 0, sizeof *m);
  if (!gst_structure_get_double (s, "volume", &m->volume) ||
      !gst_structure_get_double (s, "stderr", &m->stderr_) ||
      !gst_structure_get_double (s, "raw-volume", &m->raw_volume) ||
      !gst_structure_get_double (s, "box-volume", &m->box_volume) ||
      !gst_structure_get_uint64 (s, "points", &m->points) ||
      !gst_structure_get_uint64 (s, "hits", &m->hits) ||
      !gst_structure_get_uint (s, "views", &m->views) ||
      !gst_structure_get_boolean (s, "complete", &m->complete) ||
      !gst_structure_get_int64 (s, "object-id", &m->object_id) ||
      !gst_structure_get_uint64 (s, "pts", &m->pts) ||
      !gst_structure_get_uint64 (s, "running-time", &m->running_time) ||
      box == NULL || gst_value_array_get_size (box) != 6)
    return FALSE;
  for (i = 0; i < 6; i++)
    m->box[i] = g_value_get_double (gst_value_array_get_value (box, i));
  /* mass is present only when a density is set; the meta then holds -1. */
  if (!gst_structure_get_double (s, "mass", &m->mass))
    m->mass = -1;
  return TRUE;
}

static gboolean
same (const Measurement * a, const Measurement * b)
{
  guint i;
  for (i = 0; i < 6; i++)
    if (a->box[i] != b->box[i])
      return FALSE;
  /* Both carry the same doubles: compare exactly. */
  return a->volume == b->volume && a->stderr_ == b->stderr_ &&
      a->raw_volume == b->raw_volume && a->box_volume == b->box_volume &&
      a->mass == b->mass && a->points == b->points && a->hits == b->hits &&
      a->views == b->views && !a->complete == !b->complete &&
      a->object_id == b->object_id && a->pts == b->pts &&
      a->running_time == b->running_time;
}

static void
print (const char *from, guint n, const Measurement * m)
{
  g_print ("%-4s #%u  volume %.3f cm^3 +- %.3f  raw %.3f  hits %" G_GUINT64_FORMAT
      "/%" G_GUINT64_FORMAT "  views %u  complete %s  pts %" GST_TIME_FORMAT "\n",
      from, n, m->volume, m->stderr_, m->raw_volume, m->hits, m->points, m->views,
      m->complete ? "yes" : "no", GST_TIME_ARGS (m->pts));
}

int
main (int argc, char *argv[])
{
  const char *rig = argc > 1 ? argv[1] : "calibration/rig/default-rig.yml";
  const int frames = argc > 2 ? atoi (argv[2]) : 3;
  const int points = argc > 3 ? atoi (argv[3]) : 100000;
  GArray *from_bus = g_array_new (FALSE, FALSE, sizeof (Measurement));
  GError *error = NULL;
  GString *desc;
  GstElement *pipeline, *sink;
  GstPad *pad;
  GstBus *bus;
  gboolean done = FALSE, failed = FALSE;
  guint i, disagree = 0;
  int cam;

  gst_init (&argc, &argv);
  from_meta = g_array_new (FALSE, FALSE, sizeof (Measurement));

  desc = g_string_new (NULL);
  g_string_append_printf (desc, "mcvolume name=m rig=\"%s\" points=%d ! fakesink name=out", rig,
      points);
  for (cam = 0; cam < 5; cam++)
    g_string_append_printf (desc, " mcvscenesrc camera=%d num-buffers=%d ! silhouettesegment "
        "! m.sink_%d", cam, frames, cam);
  g_print ("pipeline: %s\n", desc->str);
  pipeline = gst_parse_launch (desc->str, &error);
  g_string_free (desc, TRUE);
  if (pipeline == NULL) {
    g_printerr ("cannot build the pipeline: %s\n", error->message);
    return 2;
  }

  sink = gst_bin_get_by_name (GST_BIN (pipeline), "out");
  pad = gst_element_get_static_pad (sink, "sink");
  gst_pad_add_probe (pad, GST_PAD_PROBE_TYPE_BUFFER, on_buffer, NULL, NULL);
  gst_object_unref (pad);
  gst_object_unref (sink);

  bus = gst_element_get_bus (pipeline);
  if (gst_element_set_state (pipeline, GST_STATE_PLAYING) == GST_STATE_CHANGE_FAILURE) {
    failed = TRUE;
    done = TRUE;
  }
  while (!done) {
    GstMessage *msg = gst_bus_timed_pop_filtered (bus, GST_CLOCK_TIME_NONE,
        GST_MESSAGE_ELEMENT | GST_MESSAGE_EOS | GST_MESSAGE_ERROR);
    switch (GST_MESSAGE_TYPE (msg)) {
      case GST_MESSAGE_ELEMENT:
        if (gst_message_has_name (msg, "mcvolume")) {
          Measurement m;
          if (parse_message (gst_message_get_structure (msg), &m))
            g_array_append_val (from_bus, m);
          else {
            g_printerr ("malformed mcvolume message: %" GST_PTR_FORMAT "\n",
                gst_message_get_structure (msg));
            failed = TRUE;
          }
        }
        break;
      case GST_MESSAGE_ERROR:{
        GError *err = NULL;
        gchar *dbg = NULL;
        gst_message_parse_error (msg, &err, &dbg);
        g_printerr ("error from %s: %s\n%s\n", GST_OBJECT_NAME (msg->src), err->message,
            dbg ? dbg : "");
        g_clear_error (&err);
        g_free (dbg);
        failed = TRUE;
        done = TRUE;
        break;
      }
      default:                 /* EOS: every buffer has passed the probe */
        done = TRUE;
        break;
    }
    gst_message_unref (msg);
  }
  gst_element_set_state (pipeline, GST_STATE_NULL);
  gst_object_unref (bus);
  gst_object_unref (pipeline);

  g_mutex_lock (&lock);
  for (i = 0; i < MAX (from_bus->len, from_meta->len); i++) {
    const Measurement *b = i < from_bus->len ? &g_array_index (from_bus, Measurement, i) : NULL;
    const Measurement *m = i < from_meta->len ? &g_array_index (from_meta, Measurement, i) : NULL;
    if (b)
      print ("bus", i, b);
    if (m)
      print ("meta", i, m);
    if (!b || !m || !same (b, m)) {
      g_print ("      #%u: bus and meta DISAGREE\n", i);
      disagree++;
    }
  }
  g_print ("%u measurements on the bus, %u metas, %u disagreeing\n", from_bus->len,
      from_meta->len, disagree);
  if (from_bus->len == 0)
    failed = TRUE;
  g_mutex_unlock (&lock);
  g_array_free (from_bus, TRUE);
  g_array_free (from_meta, TRUE);
  return failed ? 2 : (disagree ? 1 : 0);
}
