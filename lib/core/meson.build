mcv_lib_sources += files(
  'camera.cc',
  'view.cc',
  'calibration.cc',
  'bounds.cc',
  'sampler.cc',
  'estimator.cc',
  'record.cc',
  'measure.cc',
  'kernel.cc',
  'adaptive.cc',
  'carving.cc',
)
