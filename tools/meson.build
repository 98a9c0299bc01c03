# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Command-line tools: fit the adjustment factor of a product class, and the
# accuracy report's program (scripts/accuracy-report.sh runs it).
# What every tool shares (tool.h): the command line on GLib's GOption,
# --help and --version (the project's version, config.h). mcv-calibrate
# builds tool.cc itself (calibration/ comes first).
glib_dep = dependency('glib-2.0')
mcv_tool = static_library('mcv-tool', 'tool.cc', include_directories : config_inc,
  dependencies : glib_dep)
mcv_tool_dep = declare_dependency(link_with : mcv_tool,
  include_directories : include_directories('.'), dependencies : [mcv_dep, glib_dep])
# The fit's input readers (json-glib), shared with their fuzz target (tests/fuzz).
json_glib_dep = dependency('json-glib-1.0')
mcv_fit_input = static_library('mcv-fit-input', 'fit_input.cc',
  dependencies : [mcv_dep, json_glib_dep])
mcv_fit_input_dep = declare_dependency(link_with : mcv_fit_input,
  include_directories : include_directories('.'), dependencies : [mcv_dep, json_glib_dep])
# The development data's reader (tools/devdata), shared by the tools and
# tests that use data/dev.
mcv_devdata = static_library('mcv-devdata', 'devdata/devdata.cc', 'devdata/scaled_rig.cc',
  'devdata/perturb.cc',
  dependencies : mcv_dep)
mcv_devdata_dep = declare_dependency(link_with : mcv_devdata,
  include_directories : include_directories('devdata'), dependencies : mcv_dep)
mcv_fit_adjustment = executable('mcv-fit-adjustment', 'mcv-fit-adjustment.cc',
  dependencies : [mcv_fit_input_dep, mcv_tool_dep], install : true)
mcv_accuracy = executable('mcv-accuracy', 'mcv-accuracy.cc',
  dependencies : [mcv_devdata_dep, mcv_tool_dep], install : false)
# The development-renders report with per-view diagnostics
# (scripts/dev-report.sh runs it and writes docs/ACCURACY-DEV.md).
mcv_dev_report = executable('mcv-dev-report', 'mcv-dev-report.cc',
  dependencies : [mcv_devdata_dep, mcv_tool_dep], install : false)
# The passage hull against the exact volume on moving-belt sequences: the
# development sequence and renders of our own (docs/ACCURACY.md, belt).
mcv_passage_eval = executable('mcv-passage-eval', 'mcv-passage-eval.cc',
  dependencies : [mcv_devdata_dep, mcv_tool_dep], install : false)
# Sensor perturbations (noise, gain, offset, JPEG) against the volume
# through the real segmentation (docs/SEGMENTATION.md).
mcv_perturb_eval = executable('mcv-perturb-eval', 'mcv-perturb-eval.cc',
  dependencies : [mcv_devdata_dep, mcv_tool_dep], install : false)
