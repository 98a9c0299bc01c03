mcv_lib_sources += files(
  'camera.cc',
  'calibration.cc',
  'bounds.cc',
  'sampler.cc',
  'estimator.cc',
)
