# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# Fuzz targets: one fuzz_<name>.cc per input the project reads or is fed
# (rig and camera files, frames, silhouettes, meshes, chessboard images, the
# fit tool's records). With -Dfuzzing=enabled (clang, scripts/fuzz.sh) each
# links libFuzzer; in the ordinary build each links a replay main instead,
# and the tests below feed it every file of corpus/<name>/ and
# regressions/<name>/ (inputs that once crashed), so those stay tested by
# `meson test` (suite fuzz-replay).
fuzz_targets = {
  'calibration' : [mcv_dep],
  'segmentation' : [mcv_dep],
  'measure' : [mcv_dep],
  'mesh' : [mcv_dep],
  'chessboard' : [mcv_dep],
  'fit_input' : [mcv_dep, mcv_fit_input_dep],
}

fuzz_env = environment()
fuzz_env.set('ASAN_OPTIONS', 'detect_leaks=1')
fuzz_env.set('UBSAN_OPTIONS', 'halt_on_error=1:print_stacktrace=1')

foreach name, deps : fuzz_targets
  inputs = [meson.current_source_dir() / 'corpus' / name,
            meson.current_source_dir() / 'regressions' / name]
  if get_option('fuzzing').enabled()
    exe = executable('fuzz_' + name, 'fuzz_' + name + '.cc', 'fuzz_input.cc',
      dependencies : deps,
      cpp_args : ['-fsanitize=fuzzer'],
      link_args : ['-fsanitize=fuzzer'])
    # libFuzzer runs each input of the folders once with -runs=0.
    test('fuzz-' + name, exe, args : ['-runs=0'] + inputs, env : fuzz_env,
      suite : 'fuzz-replay', timeout : 300)
  else
    exe = executable('fuzz-replay-' + name, 'fuzz_' + name + '.cc', 'fuzz_input.cc',
      'replay_main.cc', dependencies : deps)
    test('fuzz-replay-' + name, exe, args : inputs, env : fuzz_env,
      suite : 'fuzz-replay', timeout : 300)
  endif
endforeach

# Writes the seed corpora (not a test):
#   fuzz-make-seeds "$PWD" tests/fuzz/corpus
if not get_option('fuzzing').enabled()
  executable('fuzz-make-seeds', 'make_seeds.cc', dependencies : mcv_dep)
endif
