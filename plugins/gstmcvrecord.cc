// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
/* gst-mcvolume
 *
 * The measurement record as mcvolume's message and meta (gstmcvrecord.h):
 * two visitors of lib's one list of fields (mcv::VisitFields).
 */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include "gstmcvrecord.h"
#include "gstmcvutil.h"

#include <cstddef>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace {

/* Each field into the structure, with the message's types. */
class StructureWriter : public mcv::RecordFieldVisitor
{
public:
  explicit StructureWriter (GstStructure * st) : st_ (st) {}

  void Number (const char *name, double &value, bool *present) override
  {
    GValue v = G_VALUE_INIT;
    g_value_init (&v, G_TYPE_DOUBLE);
    g_value_set_double (&v, value);
    /* An optional number after the box (the mass) waits with it. */
    Put (name, &v, present && holding_ ());
  }
  void Count (const char *name, uint64_t & value) override
  {
    Uint64 (name, value);
  }
  void SmallCount (const char *name, int &value) override
  {
    GValue v = G_VALUE_INIT;
    g_value_init (&v, G_TYPE_UINT);
    g_value_set_uint (&v, (guint) value);
    Put (name, &v, false);
  }
  void IntegerOrNull (const char *name, int64_t & value) override
  {
    GValue v = G_VALUE_INIT;
    g_value_init (&v, G_TYPE_INT64);
    g_value_set_int64 (&v, value >= 0 ? value : -1);
    Put (name, &v, false);
  }
  void TimeOrNull (const char *name, int64_t & ns) override
  {
    Uint64 (name, ns >= 0 ? (guint64) ns : GST_CLOCK_TIME_NONE);
  }
  void Flag (const char *name, bool &value) override
  {
    GValue v = G_VALUE_INIT;
    g_value_init (&v, G_TYPE_BOOLEAN);
    g_value_set_boolean (&v, value);
    Put (name, &v, false);
  }
  void Text (const char *name, std::string & value, bool *) override
  {
    GValue v = G_VALUE_INIT;
    g_value_init (&v, G_TYPE_STRING);
    g_value_set_string (&v, value.c_str ());
    Put (name, &v, false);
  }
  void Names (const char *name, std::vector < std::string > &value) override
  {
    /* The message has always carried the box and the mass after the
     * sampler and bounds, just before the first list of view names. */
    Release ();
    /* An array, as the box and the sets are (a GstValueList until 0.1.0). */
    GValue names = G_VALUE_INIT;
    g_value_init (&names, GST_TYPE_ARRAY);
    for (const std::string & n : value) {
      GValue v = G_VALUE_INIT;
      g_value_init (&v, G_TYPE_STRING);
      g_value_set_string (&v, n.c_str ());
      gst_value_array_append_and_take_value (&names, &v);
    }
    Put (name, &names, false);
  }
  void BoxField (const char *name, mcv::Box & b) override
  {
    GValue box = G_VALUE_INIT;
    const gdouble bounds[6] = { b.x_l, b.x_u, b.y_l, b.y_u, b.z_l, b.z_u };
    g_value_init (&box, GST_TYPE_ARRAY);
    mcv_value_array_from_doubles (&box, bounds, 6);
    Put (name, &box, !released_);
  }
  void SetList (const char *name, std::vector < uint64_t > &value, bool *) override
  {
    GValue sets = G_VALUE_INIT;
    g_value_init (&sets, GST_TYPE_ARRAY);
    for (guint64 index : value) {
      GValue v = G_VALUE_INIT;
      g_value_init (&v, G_TYPE_UINT64);
      g_value_set_uint64 (&v, index);
      gst_value_array_append_and_take_value (&sets, &v);
    }
    Put (name, &sets, false);
  }

  /* Whatever still waits (a record without view-name lists). */
  void Release ()
  {
    for (auto & [name, value] : held_)
      gst_structure_take_value (st_, name, &value);
    held_.clear ();
    released_ = true;
  }

private:
  bool holding_ () const
  {
    return !held_.empty ();
  }
  void Uint64 (const char *name, guint64 value)
  {
    GValue v = G_VALUE_INIT;
    g_value_init (&v, G_TYPE_UINT64);
    g_value_set_uint64 (&v, value);
    Put (name, &v, false);
  }
  void Put (const char *name, GValue * value, bool hold)
  {
    if (hold)
      held_.emplace_back (name, *value);
    else
      gst_structure_take_value (st_, name, value);
  }

  GstStructure *st_;
  std::vector < std::pair < const char *, GValue >> held_;
  bool released_ = false;
};

/* The meta's members, named as in its C struct (gstmcvolumemeta.h). A
 * record field fills the member of its name with '-' as '_' (and C's
 * `stderr` macro's trailing '_' dropped); fields the meta does not carry
 * are skipped. Its ABI is fixed: a new record field does not come here. */
struct MetaMember
{
  const char *name;
  size_t offset;
  size_t size;
};

#define MCV_META_MEMBER(m) \
  { #m, offsetof (GstMcVolumeMeta, m), sizeof (((GstMcVolumeMeta *) nullptr)->m) }

const MetaMember kMetaMembers[] = {
  MCV_META_MEMBER (volume), MCV_META_MEMBER (stderr_), MCV_META_MEMBER (raw_volume),
  MCV_META_MEMBER (adjustment), MCV_META_MEMBER (points), MCV_META_MEMBER (hits),
  MCV_META_MEMBER (box), MCV_META_MEMBER (box_volume), MCV_META_MEMBER (views),
  MCV_META_MEMBER (complete), MCV_META_MEMBER (object_id), MCV_META_MEMBER (pts),
  MCV_META_MEMBER (running_time), MCV_META_MEMBER (mass),
  MCV_META_MEMBER (shared_views),
};

#undef MCV_META_MEMBER

class MetaWriter : public mcv::RecordFieldVisitor
{
public:
  explicit MetaWriter (GstMcVolumeMeta * m) : m_ (m) {}

  void Number (const char *name, double &value, bool *) override
  {
    Set < gdouble > (name, value);
  }
  void Count (const char *name, uint64_t & value) override
  {
    Set < guint64 > (name, value);
  }
  void SmallCount (const char *name, int &value) override
  {
    Set < guint > (name, (guint) value);
  }
  void IntegerOrNull (const char *name, int64_t & value) override
  {
    Set < gint64 > (name, value);
  }
  void TimeOrNull (const char *name, int64_t & ns) override
  {
    Set < GstClockTime > (name, ns >= 0 ? (GstClockTime) ns : GST_CLOCK_TIME_NONE);
  }
  void Flag (const char *name, bool &value) override
  {
    Set < gboolean > (name, value);
  }
  void Text (const char *, std::string &, bool *) override
  {
  }
  /* A list of view names as how many. */
  void Names (const char *name, std::vector < std::string > &value) override
  {
    Set < guint > (name, (guint) value.size ());
  }
  void BoxField (const char *name, mcv::Box & b) override
  {
    if (gdouble * box = static_cast < gdouble * >(Member (name, 6 * sizeof (gdouble)))) {
      const gdouble bounds[6] = { b.x_l, b.x_u, b.y_l, b.y_u, b.z_l, b.z_u };
      std::memcpy (box, bounds, sizeof bounds);
    }
  }
  void SetList (const char *, std::vector < uint64_t > &, bool *) override
  {
  }

private:
  void *Member (const char *field, size_t size)
  {
    std::string name = field;
    for (char &c : name)
      if (c == '-')
        c = '_';
    for (const MetaMember & member : kMetaMembers) {
      std::string member_name = member.name;
      if (member_name.back () == '_')
        member_name.pop_back ();
      if (member_name != name)
        continue;
      g_assert (member.size == size);
      return reinterpret_cast < char *>(m_) + member.offset;
    }
    return nullptr;
  }
  template < class T > void Set (const char *name, T value)
  {
    if (void *p = Member (name, sizeof (T)))
      std::memcpy (p, &value, sizeof (T));
  }

  GstMcVolumeMeta *m_;
};

}  // namespace

GstStructure *
mcv_record_to_structure (const mcv::MeasurementRecord & r)
{
  GstStructure *st = gst_structure_new_empty ("mcvolume");
  StructureWriter writer (st);
  mcv::VisitFields (r, writer);
  writer.Release ();
  return st;
}

void
mcv_record_to_meta (const mcv::MeasurementRecord & r, GstMcVolumeMeta * m)
{
  /* Optional fields are visited only when present: a record without a mass
   * leaves the meta's mark of none (gstmcvolumemeta.h). */
  m->mass = -1.0;
  MetaWriter writer (m);
  mcv::VisitFields (r, writer);
}

void
mcv_record_register_custom_meta (void)
{
  static gsize registered = 0;
  if (g_once_init_enter (&registered)) {
    /* No tags: the record describes the scene, not the pixels, so
     * transforms keep it; the default transform copies the structure. */
    static const gchar *tags[] = { NULL };
    gst_meta_register_custom (MCV_CUSTOM_META_NAME, tags, NULL, NULL, NULL);
    g_once_init_leave (&registered, 1);
  }
}

void
mcv_record_add_custom_meta (const mcv::MeasurementRecord & r, GstBuffer * buf)
{
  mcv_record_register_custom_meta ();
  GstCustomMeta *meta = gst_buffer_add_custom_meta (buf, MCV_CUSTOM_META_NAME);
  if (!meta)
    return;
  GstStructure *fields = mcv_record_to_structure (r);
  gst_structure_foreach (fields, [](GQuark field, const GValue * value, gpointer data) -> gboolean {
        gst_structure_id_set_value (static_cast < GstStructure * >(data), field, value);
        return TRUE;
      }, gst_custom_meta_get_structure (meta));
  gst_structure_free (fields);
}
