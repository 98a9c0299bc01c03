/* SPDX-License-Identifier: LGPL-2.1-or-later
 * Copyright (C) 2026 gst-mcvolume developers */
/* Property tables shared by the elements.
 *
 * Most properties of an element are a value kept in a member of its
 * settings struct: set_property copies the GValue in, get_property copies
 * it out, both under the object lock. A McvPropertyTable binds each such
 * property to its member when class_init installs it, so that one line
 * declares the property and neither accessor needs a case for it. A
 * property with more to do than store a value (one that checks its value
 * beyond the param spec, calls the base class, or is computed on reading)
 * is installed with AddCustom and handled by the element itself.
 *
 * Members of these types can be bound: std::string and gchar * (string
 * properties; an empty std::string reads back as NULL), gboolean and gint,
 * guint, guint64 (GstClockTime), gdouble, an enum type (enum properties)
 * and GValue (boxed values such as GstValueArray, copied whole).
 */
#pragma once

#include <gst/gst.h>

#include <functional>
#include <string>
#include <type_traits>
#include <vector>

namespace mcv_props {

inline void
from_value (const GValue * v, std::string * out)
{
  const gchar *s = g_value_get_string (v);
  *out = s ? s : "";
}

inline void
to_value (const std::string & in, GValue * v)
{
  g_value_set_string (v, in.empty ()? NULL : in.c_str ());
}

inline void
from_value (const GValue * v, gchar ** out)
{
  g_free (*out);
  *out = g_value_dup_string (v);
}

inline void
to_value (gchar * const &in, GValue * v)
{
  g_value_set_string (v, in);
}

/* gboolean is a gint: the param spec's type says which the value holds. */
inline void
from_value (const GValue * v, gint * out)
{
  *out = G_VALUE_HOLDS_BOOLEAN (v) ? g_value_get_boolean (v) : g_value_get_int (v);
}

inline void
to_value (const gint & in, GValue * v)
{
  if (G_VALUE_HOLDS_BOOLEAN (v))
    g_value_set_boolean (v, in);
  else
    g_value_set_int (v, in);
}

/* Numbers: the GValue accessors of each type. */
template <typename T> struct GValueAccess;
template <> struct GValueAccess<guint>
{
  static constexpr auto get = g_value_get_uint;
  static constexpr auto set = g_value_set_uint;
};
template <> struct GValueAccess<guint64>
{
  static constexpr auto get = g_value_get_uint64;
  static constexpr auto set = g_value_set_uint64;
};
template <> struct GValueAccess<gdouble>
{
  static constexpr auto get = g_value_get_double;
  static constexpr auto set = g_value_set_double;
};

template <typename T>
decltype (GValueAccess<T>::get, void ())
from_value (const GValue * v, T * out)
{
  *out = GValueAccess<T>::get (v);
}

template <typename T>
decltype (GValueAccess<T>::set, void ())
to_value (const T & in, GValue * v)
{
  GValueAccess<T>::set (v, in);
}

/* A boxed value kept as a GValue of the property's type. */
inline void
from_value (const GValue * v, GValue * out)
{
  g_value_copy (v, g_value_reset (out));
}

inline void
to_value (const GValue & in, GValue * v)
{
  g_value_copy (&in, v);
}

template <typename E>
typename std::enable_if<std::is_enum<E>::value>::type
from_value (const GValue * v, E * out)
{
  *out = (E) g_value_get_enum (v);
}

template <typename E>
typename std::enable_if<std::is_enum<E>::value>::type
to_value (const E & in, GValue * v)
{
  g_value_set_enum (v, in);
}

}  // namespace mcv_props

/* The properties of one element class whose value lives in a member of S.
 * Ids are given out in the order properties are added, from 1. */
template <typename S>
class McvPropertyTable
{
public:
  /* Installs pspec on klass, bound to member; returns its id. */
  template <typename T>
  guint Add (GObjectClass * klass, GParamSpec * pspec, T S::*member)
  {
    Entry e;
    e.set = [member] (S & s, const GValue * v) { mcv_props::from_value (v, &(s.*member)); };
    e.get = [member] (const S & s, GValue * v) { mcv_props::to_value (s.*member, v); };
    return Install (klass, pspec, e);
  }

  /* Installs pspec for the element to handle itself; returns its id. */
  guint AddCustom (GObjectClass * klass, GParamSpec * pspec)
  {
    return Install (klass, pspec, Entry ());
  }

  /* Stores value in s when id is a bound property; false otherwise (a
   * custom property, or an id the table does not know). */
  bool Set (S & s, guint id, const GValue * value) const
  {
    const Entry *e = Find (id);
    if (!e)
      return false;
    e->set (s, value);
    return true;
  }

  /* Reads the bound property id out of s; false as for Set. */
  bool Get (const S & s, guint id, GValue * value) const
  {
    const Entry *e = Find (id);
    if (!e)
      return false;
    e->get (s, value);
    return true;
  }

  /* The whole of set_property / get_property for an element whose
   * properties are all bound: under the object lock, an unknown id
   * warned about as GObject does. */
  void SetProperty (GObject * object, S & s, guint id, const GValue * value,
      GParamSpec * pspec) const
  {
    GST_OBJECT_LOCK (object);
    if (!Set (s, id, value))
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, id, pspec);
    GST_OBJECT_UNLOCK (object);
  }

  void GetProperty (GObject * object, const S & s, guint id, GValue * value,
      GParamSpec * pspec) const
  {
    GST_OBJECT_LOCK (object);
    if (!Get (s, id, value))
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, id, pspec);
    GST_OBJECT_UNLOCK (object);
  }

private:
  struct Entry
  {
    std::function<void (S &, const GValue *)> set;
    std::function<void (const S &, GValue *)> get;
  };

  guint Install (GObjectClass * klass, GParamSpec * pspec, const Entry & e)
  {
    entries_.push_back (e);
    const guint id = (guint) entries_.size ();
    g_object_class_install_property (klass, id, pspec);
    return id;
  }

  const Entry *Find (guint id) const
  {
    if (id == 0 || id > entries_.size () || !entries_[id - 1].set)
      return nullptr;
    return &entries_[id - 1];
  }

  std::vector<Entry> entries_;
};
