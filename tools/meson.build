# Command-line tools: fit the adjustment factor of a product class, and the
# accuracy report's program (scripts/accuracy-report.sh runs it).
mcv_fit_adjustment = executable('mcv-fit-adjustment', 'mcv-fit-adjustment.cc',
  install : true)
mcv_accuracy = executable('mcv-accuracy', 'mcv-accuracy.cc',
  dependencies : mcv_dep, install : false)
# The development-renders report with per-view diagnostics
# (scripts/dev-report.sh runs it and writes docs/ACCURACY-DEV.md).
mcv_dev_report = executable('mcv-dev-report', 'mcv-dev-report.cc',
  dependencies : mcv_dep, install : false)
