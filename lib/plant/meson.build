# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# The plant link's store-and-forward spool (SQLite), apart from the core
# library so that only what talks to the plant links libsqlite3.
mcv_plant_lib = static_library('mcv-plant', 'spool.cc',
  include_directories : [lib_inc],
  dependencies : [sqlite_dep],
  pic : true)
mcv_plant_dep = declare_dependency(link_with : mcv_plant_lib,
  include_directories : lib_inc,
  dependencies : [sqlite_dep])
