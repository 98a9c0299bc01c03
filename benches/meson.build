# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Benchmarks (issue 5): Google Benchmark programs for lib/, and the pipeline
# benchmark script. Built by meson, never run as (timed) tests:
#   build/benches/mcv-bench-kernel     the Monte Carlo kernel against the
#                                      straightforward loop, bounds, renderer
#   build/benches/mcv-bench-segment    segmentation per frame and format
#   build/benches/mcv-bench-passage    one object's passage hull (core/passage.h)
#   build/benches/mcv-bench-stop       how long mcvolume takes to stop a
#                                      measurement under way
#   benches/pipeline-bench.sh BUILD    the elements in gst-launch pipelines
# docs/PERFORMANCE.md has the figures and how to rerun them.
benchmark_dep = dependency('benchmark', required : get_option('benchmarks'))
if benchmark_dep.found()
  bench_common = static_library('mcv-bench-common', 'bench_scene.cc',
    dependencies : [mcv_dep, opencv_dep])
  bench_common_dep = declare_dependency(link_with : bench_common,
    dependencies : [mcv_dep, opencv_dep, benchmark_dep, thread_dep])
  executable('mcv-bench-kernel', 'kernel_bench.cc', dependencies : bench_common_dep)
  executable('mcv-bench-segment', 'segment_bench.cc', dependencies : bench_common_dep)
  executable('mcv-bench-passage', 'passage_bench.cc', dependencies : bench_common_dep)
endif

# Needs no Google Benchmark: a GStreamer program timing one stop at a time.
if get_option('benchmarks').allowed()
  executable('mcv-bench-stop', 'stop_bench.cc',
    cpp_args : ['-DMCV_SOURCE_DIR="@0@"'.format(meson.project_source_root()),
                '-DMCV_BUILD_DIR="@0@"'.format(meson.project_build_root())],
    dependencies : [gst_dep])
endif
