mcv_lib_sources += files(
  'hysteresis.cc',
  'segmentation.cc',
)
