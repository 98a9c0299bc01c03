#!/usr/bin/env python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
"""Measures the paper's ball from five synthetic cameras and prints every
measurement as it arrives on the bus (the `mcvolume` element message), and
reads the same records field by field from the output buffers' meta (the
`GstMcVolumeCustomMeta` custom meta) in a pad probe.

    python3 measure-bus.py [--rig RIG] [--frames N] [--points N]

Needs Debian's python3-gi, python3-gst-1.0 and gir1.2-gstreamer-1.0, and the
plugin where GStreamer finds it (installed, or GST_PLUGIN_PATH_1_0 set to
the build tree's plugins folder). Exits non-zero if the pipeline fails,
gives no measurement, or the meta does not hold what the bus said.
"""
import argparse
import sys

import gi

gi.require_version('Gst', '1.0')
from gi.repository import Gst  # noqa: E402


def say(line):
    """One line on stdout in one write: the pad probe runs on the streaming
    thread while the main thread reads the bus, and print() writes the text
    and its newline apart, so two threads' lines could run together."""
    sys.stdout.write(line + '\n')
    sys.stdout.flush()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--rig', default='calibration/rig/default-rig.yml')
    parser.add_argument('--frames', type=int, default=3)
    parser.add_argument('--points', type=int, default=100000)
    args = parser.parse_args()

    Gst.init(None)
    desc = (f'mcvolume name=m rig="{args.rig}" points={args.points}'
            ' ! fakesink name=out')
    for cam in range(5):
        desc += (f' mcvscenesrc camera={cam} num-buffers={args.frames}'
                 f' ! silhouettesegment ! m.sink_{cam}')
    print('pipeline:', desc, flush=True)
    pipeline = Gst.parse_launch(desc)

    # Each output buffer carries its record as a custom meta whose structure
    # holds the fields of docs/RECORD.md, as the message does.
    from_meta = []

    def read_meta(pad, info):
        meta = info.get_buffer().get_custom_meta('GstMcVolumeCustomMeta')
        if meta is not None:
            s = meta.get_structure()
            from_meta.append((s.get_value('id'), s.get_value('volume')))
            say(f'meta: record {s.get_value("id")}  volume {s.get_value("volume"):.2f} cm^3'
                f'  calibration {s.get_value("calibration")[:12]}')
        return Gst.PadProbeReturn.OK

    sinkpad = pipeline.get_by_name('out').get_static_pad('sink')
    sinkpad.add_probe(Gst.PadProbeType.BUFFER, read_meta)

    bus = pipeline.get_bus()
    if pipeline.set_state(Gst.State.PLAYING) == Gst.StateChangeReturn.FAILURE:
        msg = bus.pop_filtered(Gst.MessageType.ERROR)
        print('cannot start:', msg.parse_error()[0].message if msg else '?', file=sys.stderr)
        return 2

    measured = 0
    from_bus = []
    status = 0
    while True:
        msg = bus.timed_pop_filtered(
            Gst.CLOCK_TIME_NONE,
            Gst.MessageType.ELEMENT | Gst.MessageType.EOS | Gst.MessageType.ERROR)
        if msg.type == Gst.MessageType.ELEMENT and msg.has_name('mcvolume'):
            s = msg.get_structure()
            # Fields as in docs/RECORD.md; mass only when a density is set.
            ok_v, volume = s.get_double('volume')
            ok_e, stderr = s.get_double('stderr')
            ok_c, complete = s.get_boolean('complete')
            ok_p, pts = s.get_uint64('pts')
            if not (ok_v and ok_e and ok_c and ok_p):
                print('malformed message:', s.to_string(), file=sys.stderr)
                status = 2
                continue
            from_bus.append((s.get_string('id'), volume))
            _, views = s.get_uint('views')
            mass = f'  mass {s.get_double("mass")[1]:.1f} g' if s.has_field('mass') else ''
            say(f'volume {volume:.2f} cm^3 +- {stderr:.3f} cm^3 (standard error)'
                f'  views {views}  complete {"yes" if complete else "no"}'
                f'  pts {pts / Gst.SECOND:.3f} s{mass}')
            measured += 1
        elif msg.type == Gst.MessageType.ERROR:
            err, debug = msg.parse_error()
            print(f'error from {msg.src.get_name()}: {err.message}\n{debug}', file=sys.stderr)
            status = 2
            break
        elif msg.type == Gst.MessageType.EOS:
            break
    pipeline.set_state(Gst.State.NULL)
    print(f'{measured} measurements')
    if measured == 0:
        status = status or 1
    if from_meta == from_bus:
        print(f'{len(from_meta)} records in the meta, the same ids and volumes as on the bus')
    else:
        print(f'the meta holds {from_meta}, the bus said {from_bus}', file=sys.stderr)
        status = status or 1
    return status


if __name__ == '__main__':
    sys.exit(main())
