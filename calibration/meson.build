# mcv-calibrate: the Zhang's-method calibration tool (docs/CALIBRATION.md).
mcv_calibrate = executable('mcv-calibrate', 'mcv-calibrate.cc',
  include_directories : config_inc,
  dependencies : [mcv_dep],
  install : true)

# The sample rig's calibration files, shipped for the synthetic demo and as
# examples of the format. They are added to the tree separately; until they
# all exist nothing is installed, and a partial set is an error rather than a
# silently incomplete install.
mcv_rig_files = ['default-rig.yml', 'cam0.yml', 'cam1.yml', 'cam2.yml', 'cam3.yml', 'cam4.yml']
mcv_fs = import('fs')
mcv_rig_present = []
foreach f : mcv_rig_files
  if mcv_fs.is_file('rig' / f)
    mcv_rig_present += f
  endif
endforeach
if mcv_rig_present.length() == mcv_rig_files.length()
  install_data(files('rig' / 'default-rig.yml', 'rig' / 'cam0.yml', 'rig' / 'cam1.yml',
                     'rig' / 'cam2.yml', 'rig' / 'cam3.yml', 'rig' / 'cam4.yml'),
    install_dir : get_option('datadir') / 'gst-mcvolume' / 'rig')
elif mcv_rig_present.length() > 0
  error('calibration/rig/ holds only ' + ', '.join(mcv_rig_present) + ' of ' +
        ', '.join(mcv_rig_files))
endif
