/* gst-mcvolume
 *
 * The measurement record as mcvolume's message and meta (gstmcvrecord.h).
 */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include "gstmcvrecord.h"
#include "gstmcvutil.h"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

GstStructure *
mcv_record_to_structure (const mcv::MeasurementRecord & r)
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

void
mcv_record_to_meta (const mcv::MeasurementRecord & r, GstMcVolumeMeta * m)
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
