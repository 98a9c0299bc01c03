/* SPDX-License-Identifier: LGPL-2.1-or-later
 * Copyright (C) 2026 gst-mcvolume developers */
/* gst-mcvolume
 *
 * The measurement record (lib's mcv::MeasurementRecord) as mcvolume posts
 * it: the `mcvolume` element message's structure and the GstMcVolumeMeta.
 * The fields are those of docs/RECORD.md.
 */
#pragma once

#include <gst/gst.h>

#include <gst/mcvolume/gstmcvolumemeta.h>

#include "core/record.h"

/* The record as the structure of the `mcvolume` element message. */
GstStructure *mcv_record_to_structure (const mcv::MeasurementRecord & r);

/* The record's numeric fields into a meta. */
void mcv_record_to_meta (const mcv::MeasurementRecord & r, GstMcVolumeMeta * m);

/* The name of the structure-backed custom meta that carries every field of
 * the record, as the message's structure does, for bindings (Python:
 * Gst.Buffer.get_custom_meta). */
#define MCV_CUSTOM_META_NAME "GstMcVolumeCustomMeta"

/* Registers the custom meta (once; gst_meta_register_custom). */
void mcv_record_register_custom_meta (void);

/* Adds a custom meta holding the record's fields to the buffer. */
void mcv_record_add_custom_meta (const mcv::MeasurementRecord & r, GstBuffer * buf);
