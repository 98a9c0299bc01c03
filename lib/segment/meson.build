mcv_lib_sources += files(
  'segmentation.cc',
)
