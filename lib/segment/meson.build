mcv_lib_sources += files(
  'edges.cc',
  'formats.cc',
  'grey_fast.cc',
  'hysteresis.cc',
  'segmentation.cc',
  'threshold.cc',
)
