/* SPDX-License-Identifier: LGPL-2.1-or-later
 * Copyright (C) 2026 gst-mcvolume developers */
/* Small helpers shared by the elements. */
#pragma once

#include <gst/gst.h>

/* GParamFlags combinations, cast once here rather than on every property. */
#define MCV_PARAM_RW \
  ((GParamFlags) (G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS))
#define MCV_PARAM_RW_READY \
  ((GParamFlags) (G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS | GST_PARAM_MUTABLE_READY))
#define MCV_PARAM_RW_PLAYING \
  ((GParamFlags) (G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS | GST_PARAM_MUTABLE_PLAYING))
#define MCV_PARAM_RO \
  ((GParamFlags) (G_PARAM_READABLE | G_PARAM_STATIC_STRINGS))

G_BEGIN_DECLS

/* Reads a GstValueArray of numbers (doubles or ints) into out (n values
 * max); returns the count, or -1 when the value holds something else. */
gint mcv_value_array_to_doubles (const GValue * value, gdouble * out, gint max);
/* Fills a GValue (already initialised to GST_TYPE_ARRAY) with doubles. */
void mcv_value_array_from_doubles (GValue * value, const gdouble * in, gint n);

/* Registers an enum type once (thread-safe) and returns it: the body of
 * every element enum's get_type function. */
GType mcv_enum_type_once (GType * type, const gchar * name, const GEnumValue * values);

G_END_DECLS
