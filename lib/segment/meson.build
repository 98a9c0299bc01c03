mcv_lib_sources += files(
  'grey_fast.cc',
  'hysteresis.cc',
  'segmentation.cc',
)
