mcv_lib_sources += files()
