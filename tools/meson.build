# Command-line tools: fit the adjustment factor of a product class, and the
# accuracy report's program (scripts/accuracy-report.sh runs it).
mcv_fit_adjustment = executable('mcv-fit-adjustment', 'mcv-fit-adjustment.cc',
  install : true)
mcv_accuracy = executable('mcv-accuracy', 'mcv-accuracy.cc',
  dependencies : mcv_dep, install : false)
