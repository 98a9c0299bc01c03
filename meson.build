# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
project('gst-mcvolume', 'cpp', 'c',
  version : '0.1.0',
  license : 'LGPL-2.1-or-later',
  meson_version : '>= 1.0.0',
  default_options : ['cpp_std=c++17', 'buildtype=debugoptimized', 'warning_level=2'])

# The fuzz build (scripts/fuzz.sh): every object carries libFuzzer's coverage
# instrumentation; the targets of tests/fuzz link the fuzzer's main.
if get_option('fuzzing').enabled()
  if meson.get_compiler('cpp').get_id() != 'clang'
    error('-Dfuzzing=enabled needs clang (CC=clang CXX=clang++ meson setup ...)')
  endif
  add_project_arguments('-fsanitize=fuzzer-no-link', language : ['c', 'cpp'])
endif

gst_req = '>= 1.22'
gst_dep = dependency('gstreamer-1.0', version : gst_req)
gstbase_dep = dependency('gstreamer-base-1.0', version : gst_req)
gstvideo_dep = dependency('gstreamer-video-1.0', version : gst_req)
gstapp_dep = dependency('gstreamer-app-1.0', version : gst_req, required : get_option('tests'))
gstcheck_dep = dependency('gstreamer-check-1.0', version : gst_req, required : get_option('tests'))
opencv_dep = dependency('opencv4', version : '>= 4.6')
eigen_dep = dependency('eigen3', version : '>= 3.4')
thread_dep = dependency('threads')
gtest_dep = dependency('gtest', main : true, required : get_option('tests'))
mosquitto_dep = dependency('libmosquitto', version : '>= 2.0')
sqlite_dep = dependency('sqlite3', version : '>= 3.31')

# By default the plugin goes below the prefix, in <libdir>/gstreamer-1.0,
# where GStreamer's own plugins are for the prefix /usr; for another prefix
# GStreamer finds it through GST_PLUGIN_PATH (README.md, docs/EMBEDDING.md).
# -Dgst_plugins_dir puts it anywhere else.
plugins_install_dir = get_option('gst_plugins_dir')
if plugins_install_dir == ''
  plugins_install_dir = get_option('libdir') / 'gstreamer-1.0'
endif

cdata = configuration_data()
cdata.set_quoted('PACKAGE', meson.project_name())
# The version of project() above, the one the plugin (gst-inspect-1.0) and
# every tool's --version show: VERSION for GStreamer's plugin descriptor,
# MCV_VERSION for the rest (config.h is on the include path of every target
# using mcv_dep).
cdata.set_quoted('VERSION', meson.project_version())
cdata.set_quoted('MCV_VERSION', meson.project_version())
cdata.set_quoted('GST_LICENSE', 'LGPL')
cdata.set_quoted('GST_PACKAGE_NAME', 'gst-mcvolume')
cdata.set_quoted('GST_PACKAGE_ORIGIN', 'Unknown package origin')
cdata.set_quoted('MCV_DATADIR', get_option('prefix') / get_option('datadir') / 'gst-mcvolume')
configure_file(output : 'config.h', configuration : cdata)
config_inc = include_directories('.')

subdir('lib')
subdir('plugins')
subdir('calibration')
subdir('pipelines')
subdir('tools')
if get_option('benchmarks').allowed()
  subdir('benches')
endif
if get_option('tests').allowed()
  subdir('tests')
endif
# The libFuzzer targets of a fuzz build without tests (scripts/fuzz.sh);
# with the tests, tests/meson.build enters tests/fuzz itself, and builds
# them there (as replay tests when fuzzing is off).
if get_option('fuzzing').enabled() and not get_option('tests').allowed()
  subdir('tests/fuzz')
endif
