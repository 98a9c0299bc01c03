# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
# The plant link: the SQLite spool on its own, then mcvmqttsink against a
# real mosquitto broker the tests start on 127.0.0.1 at a free port.
plant_spool_test = executable('plant-spool-test', 'spool_test.cc',
  dependencies : [mcv_plant_dep, gtest_dep])
test('plant-spool', plant_spool_test, env : test_env, suite : 'plant', timeout : 60)

# Against a real broker: the outage, the spool across a restart and a kill,
# two lanes into one table, and the errors of bad files.
python_plant = find_program('/usr/bin/python3', 'python3')
foreach case : [['outage', 900], ['restart', 900], ['crash', 900], ['lanes', 900], ['secure', 600],
    ['errors', 300]]
  test('plant-mqtt-' + case[0], python_plant,
    args : [files('mqtt_test.py'), case[0]],
    env : test_env, suite : 'plant', depends : mcvolume_plugin, timeout : case[1],
    is_parallel : false)
endforeach
