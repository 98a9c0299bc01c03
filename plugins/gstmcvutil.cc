// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "gstmcvutil.h"

gint
mcv_value_array_to_doubles (const GValue * value, gdouble * out, gint max)
{
  if (!GST_VALUE_HOLDS_ARRAY (value))
    return -1;
  guint n = gst_value_array_get_size (value);
  if ((gint) n > max)
    return -1;
  for (guint i = 0; i < n; i++) {
    const GValue *v = gst_value_array_get_value (value, i);
    if (G_VALUE_HOLDS_DOUBLE (v))
      out[i] = g_value_get_double (v);
    else if (G_VALUE_HOLDS_INT (v))
      out[i] = g_value_get_int (v);
    else if (G_VALUE_HOLDS_FLOAT (v))
      out[i] = g_value_get_float (v);
    else
      return -1;
  }
  return (gint) n;
}

void
mcv_value_array_from_doubles (GValue * value, const gdouble * in, gint n)
{
  for (gint i = 0; i < n; i++) {
    GValue v = G_VALUE_INIT;
    g_value_init (&v, G_TYPE_DOUBLE);
    g_value_set_double (&v, in[i]);
    gst_value_array_append_and_take_value (value, &v);
  }
}

GType
mcv_enum_type_once (GType * type, const gchar * name, const GEnumValue * values)
{
  if (g_once_init_enter (type))
    g_once_init_leave (type, g_enum_register_static (name, values));
  return *type;
}
