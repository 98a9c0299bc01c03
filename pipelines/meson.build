install_data('synthetic.sh', 'measure-images.sh', 'measure-sequence.sh', 'live.sh', 'record.sh',
  'replay.sh',
  'capture.sh',
  install_dir : get_option('datadir') / 'gst-mcvolume' / 'pipelines',
  install_mode : 'rwxr-xr-x')
