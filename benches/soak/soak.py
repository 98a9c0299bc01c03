#!/usr/bin/env python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
"""Soak driver: one soak per process, run by benches/soak.sh.

    soak.py sets     --n N       N frame sets through mcvolume (every-set)
    soak.py segment  --n N       N frames through silhouettesegment background=
    soak.py objects  --n N       N objects through trigger=per-object on a belt
    soak.py cycles   --n N       N cycles NULL -> PLAYING -> NULL of a five-camera line
    soak.py seeks    --n N       N flushing seeks on a replayed recording

Each samples this very process (VmRSS from /proc/self/status, the entries of
/proc/self/fd and /proc/self/task) as it runs, checks every record it gets
(the JSON lines on mcvolume's src pad and the `mcvolume` bus messages), and
prints one line, PASS or FAIL, with its figures; exit status 0 on PASS, 1 on
FAIL. Every wait is bounded: a state change, a seek or a stream that stops
making progress for longer than its limit is a failure naming what hung.

The plugin is found through GST_PLUGIN_PATH_1_0 (soak.sh sets it).
"""

import argparse
import array
import faulthandler
import gc
import json
import os
import subprocess
import sys
import tempfile
import threading
import time

import gi

gi.require_version("Gst", "1.0")
gi.require_version("GstApp", "1.0")
from gi.repository import Gst, GstApp  # noqa: E402,F401 (GstApp: appsrc methods)

FPS = 30
CAMERAS = 5
WIDTH, HEIGHT = 1280, 720  # the default rig's cameras
RSS_LIMIT_KB = 2048  # growth after warm-up, issue 12


class SoakFailure(Exception):
    pass


# --- The process, sampled --------------------------------------------------

def vm_rss_kb():
    """VmRSS and RssAnon (heap and stacks: what a leak grows; the rest is
    mapped files, which grow as code is first run), kB."""
    rss = anon = -1
    with open("/proc/self/status", "rb") as f:
        for line in f:
            if line.startswith(b"VmRSS:"):
                rss = int(line.split()[1])
            elif line.startswith(b"RssAnon:"):
                anon = int(line.split()[1])
    return rss, anon


def open_fds():
    return len(os.listdir("/proc/self/fd")) - 1  # less the listing's own


def threads():
    return len(os.listdir("/proc/self/task"))


class Monitor:
    """RSS, fds and threads against progress (records, cycles, seeks).

    The sample arrays are allocated once, before anything runs, so the
    monitor itself does not grow; when they are full every other sample is
    dropped and the interval doubles."""

    def __init__(self, interval=0.25, capacity=4096):
        self.interval = interval
        self.capacity = capacity
        self.t0 = time.monotonic()
        self.t = array.array("d", bytes(8 * capacity))
        self.progress = array.array("q", bytes(8 * capacity))
        self.rss = array.array("q", bytes(8 * capacity))
        self.anon = array.array("q", bytes(8 * capacity))
        self.fds = array.array("q", bytes(8 * capacity))
        self.threads = array.array("q", bytes(8 * capacity))
        self.n = 0
        self.last = 0.0

    def sample(self, progress):
        if self.n == self.capacity:
            half = self.capacity // 2
            for a in (self.t, self.progress, self.rss, self.anon, self.fds, self.threads):
                for i in range(half):
                    a[i] = a[2 * i]
            self.n = half
            self.interval *= 2
        # Python's own garbage in reference cycles waits for a collection;
        # collected here, the driver's heap keeps one size.
        gc.collect()
        i = self.n
        self.t[i] = time.monotonic() - self.t0
        self.progress[i] = progress
        self.rss[i], self.anon[i] = vm_rss_kb()
        self.fds[i] = open_fds()
        self.threads[i] = threads()
        self.n += 1
        self.last = time.monotonic()

    def maybe_sample(self, progress):
        if time.monotonic() - self.last >= self.interval:
            self.sample(progress)

    def write(self, path):
        """The samples as a table: seconds, progress, RSS kB, fds, threads."""
        with open(path, "w") as f:
            f.write("# seconds progress rss_kb rss_anon_kb fds threads\n")
            for i in range(self.n):
                f.write("%.2f %d %d %d %d %d\n" % (self.t[i], self.progress[i], self.rss[i],
                                                    self.anon[i], self.fds[i], self.threads[i]))

    def summary(self, warmup):
        """Growth after the first sample at or past `warmup`, as a dict.

        RSS counts the frames in flight at the instant of a sample (a 1280x720
        mask is 0.9 MB; queues hold a few per camera), so single samples
        scatter by several MB with nothing leaked. What a leak raises is the
        floor: growth is the lowest RSS of the last tenth of the samples less
        the lowest of the first tenth after the warm-up. `ok` is False when
        that reaches RSS_LIMIT_KB, or when fds or threads rise."""
        n = self.n
        w = next((i for i in range(n) if self.progress[i] >= warmup), n - 1)
        rss = self.rss[w:n]
        anon = self.anon[w:n]
        fds = self.fds[w:n]
        thr = self.threads[w:n]
        k = max(1, len(rss) // 10)
        first = next((i for i in range(n) if self.progress[i] >= 1), 0)
        s = {
            "samples": n - w,
            "rss_first_kb": self.rss[first],
            "window": k,
            "rss_start_kb": min(rss[:k]),
            "rss_end_kb": min(rss[-k:]),
            "rss_peak_kb": max(rss),
            "rss_growth_kb": min(rss[-k:]) - min(rss[:k]),
            "anon_growth_kb": min(anon[-k:]) - min(anon[:k]),
            "rate": ((self.progress[n - 1] - self.progress[w]) / (self.t[n - 1] - self.t[w])
                     if self.t[n - 1] > self.t[w] else 0.0),
            "fds": (fds[0], min(fds), max(fds), fds[-1]),
            "threads": (thr[0], min(thr), max(thr), thr[-1]),
        }
        # Flat, on the floor too: GLib's thread pool keeps idle threads for a
        # while after a task stops, and a descriptor can be open for an
        # instant, so single samples move by one or two; a leak stays.
        s["fds_flat"] = min(fds[-k:]) <= min(fds[:k])
        s["threads_flat"] = min(thr[-k:]) <= min(thr[:k])
        s["ok"] = s["rss_growth_kb"] < RSS_LIMIT_KB and s["fds_flat"] and s["threads_flat"]
        return s


def finish(mon, warmup, unit, args, problems):
    """The monitor's summary after `warmup` units (sets, frames, ...) of
    warm-up, its trace written when asked; resources that grew after the
    warm-up are a problem."""
    if args.trace:
        mon.write(args.trace)
    s = mon.summary(warmup)
    if not s["ok"]:
        problems.append("resources grew after warm-up (%d %s)" % (warmup, unit))
    return s


def describe(s):
    f, t = s["fds"], s["threads"]
    return ("RSS %.1f MB once running, floor %.1f MB after warm-up, %.1f at the end: "
            "growth %+.2f MB (limit 2; anonymous %+.2f MB; lowest of %d samples each), peak "
            "%.1f MB; fds %d (min %d max %d end %d); threads %d (min %d max %d end %d); "
            "%d samples" % (
                s["rss_first_kb"] / 1024, s["rss_start_kb"] / 1024, s["rss_end_kb"] / 1024,
                s["rss_growth_kb"] / 1024,
                s["anon_growth_kb"] / 1024, s["window"], s["rss_peak_kb"] / 1024,
                f[0], f[1], f[2], f[3], t[0], t[1], t[2], t[3], s["samples"]))


# --- Bounded waits ---------------------------------------------------------

class Watchdog:
    """Guards calls that block (set_state to NULL, seeks): past the deadline
    it prints FAIL naming the call, dumps the Python threads and exits."""

    def __init__(self, soak):
        self.soak = soak
        self.lock = threading.Lock()
        self.deadline = None
        self.what = None
        t = threading.Thread(target=self._run, daemon=True)
        t.start()

    def _run(self):
        while True:
            time.sleep(0.1)
            with self.lock:
                late = self.deadline is not None and time.monotonic() > self.deadline
                what = self.what
            if late:
                print("FAIL %s: %s: stuck (no return within its limit)" % (self.soak, what),
                      flush=True)
                faulthandler.dump_traceback(all_threads=True)
                os._exit(1)

    def arm(self, seconds, what):
        with self.lock:
            self.deadline = time.monotonic() + seconds
            self.what = "%s (limit %g s)" % (what, seconds)

    def disarm(self):
        with self.lock:
            self.deadline = None


def set_state(pipe, state, watchdog, what, limit=30, started=None):
    """Changes state, waiting at most `limit` s; `started()` is called
    between the request and the wait (appsrc must be fed to preroll)."""
    watchdog.arm(limit, what)
    ret = pipe.set_state(state)
    if started:
        started()
    if ret == Gst.StateChangeReturn.ASYNC:
        ret, _, _ = pipe.get_state(int(limit * Gst.SECOND))
    watchdog.disarm()
    if ret == Gst.StateChangeReturn.FAILURE:
        raise SoakFailure("%s: state change failed%s" % (what, bus_error(pipe)))
    if ret == Gst.StateChangeReturn.ASYNC:
        raise SoakFailure("%s: still changing state after %g s (stuck)" % (what, limit))


def bus_error(pipe):
    msg = pipe.get_bus().pop_filtered(Gst.MessageType.ERROR)
    if not msg:
        return ""
    err, dbg = msg.parse_error()
    return ": %s: %s" % (msg.src.get_path_string(), err.message)


class Pump:
    """Pops the bus on the main thread: counts mcvolume messages, keeps
    warnings, fails on errors, samples the monitor, and stops waiting when
    `until()` holds, at EOS, or fails when progress stalls."""

    def __init__(self, pipe, monitor, on_record=None):
        self.bus = pipe.get_bus()
        self.monitor = monitor
        self.on_record = on_record
        self.warnings = []
        self.n_warnings = 0
        self.eos = False

    def run(self, what, progress, until=lambda: False, stall=60.0, limit=None):
        types = (Gst.MessageType.EOS | Gst.MessageType.ERROR | Gst.MessageType.WARNING
                 | Gst.MessageType.ELEMENT)
        start = time.monotonic()
        last_progress, last_change = progress(), start
        while True:
            msg = self.bus.timed_pop_filtered(100 * Gst.MSECOND, types)
            while msg:
                self._handle(msg, what)
                if self.eos:
                    return
                msg = self.bus.pop_filtered(types)
            if self.monitor:
                self.monitor.maybe_sample(progress())
            if until():
                return
            now = time.monotonic()
            p = progress()
            if p != last_progress:
                last_progress, last_change = p, now
            elif now - last_change > stall:
                raise SoakFailure("%s: no progress for %g s (at %d): stuck" % (what, stall, p))
            if limit is not None and now - start > limit:
                raise SoakFailure("%s: not done within %g s (stuck)" % (what, limit))

    def _handle(self, msg, what):
        t = msg.type
        if t == Gst.MessageType.ELEMENT:
            s = msg.get_structure()
            if s is not None and s.get_name() == "mcvolume" and self.on_record:
                self.on_record(s)
        elif t == Gst.MessageType.EOS:
            self.eos = True
        elif t == Gst.MessageType.ERROR:
            err, dbg = msg.parse_error()
            raise SoakFailure("%s: error from %s: %s" % (what, msg.src.get_path_string(),
                                                          err.message))
        elif t == Gst.MessageType.WARNING:
            self.n_warnings += 1
            if len(self.warnings) < 3:
                w, _ = msg.parse_warning()
                self.warnings.append("%s: %s" % (msg.src.get_name(), w.message))

    def warning_text(self):
        if not self.n_warnings:
            return "no bus warnings"
        return "%d bus warnings (%s)" % (self.n_warnings, "; ".join(self.warnings))


def json_sink(pipe, name, handler):
    """Calls handler(record) for every JSON line reaching appsink `name`."""
    sink = pipe.get_by_name(name)
    sink.set_property("emit-signals", True)
    sink.set_property("sync", False)

    def on_sample(s):
        sample = s.emit("pull-sample")
        buf = sample.get_buffer()
        size = buf.get_size()
        if size == 0 or buf.has_flags(Gst.BufferFlags.GAP):
            return Gst.FlowReturn.OK
        for line in buf.extract_dup(0, size).splitlines():
            if line.strip():
                handler(json.loads(line))
        return Gst.FlowReturn.OK

    sink.connect("new-sample", on_sample)
    return sink


def gst_launch(line, what):
    """A helper pipeline in its own process (renders, recordings), so its
    memory never counts for the soak."""
    r = subprocess.run(["gst-launch-1.0", "-q"] + line.split(), stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        raise SoakFailure("%s failed: %s" % (what, r.stderr.strip()[-400:]))


def scene_line(rig, cam, props):
    return "mcvscenesrc rig=%s camera=%d %s" % (rig, cam, props)


class SetLedger:
    """One byte per set: how often the JSON lines and the bus messages
    named it. Allocated before the run."""

    def __init__(self, n):
        self.n = n
        self.json = bytearray(n)
        self.bus = bytearray(n)
        self.n_json = 0
        self.n_bus = 0
        self.dup_json = 0
        self.dup_bus = 0
        self.out_of_range = 0
        self.order_breaks = 0
        self.last_json = -1
        self.problems = []

    def _mark(self, seen, s, what):
        if not 0 <= s < self.n:
            self.out_of_range += 1
            self.note("%s record for set %d, beyond the %d sets pushed" % (what, s, self.n))
            return 0
        if seen[s] < 255:
            seen[s] += 1
        if seen[s] > 1:
            self.note("%s record for set %d emitted %d times" % (what, s, seen[s]))
            return 1
        return 0

    def note(self, text):
        if len(self.problems) < 5:
            self.problems.append(text)

    def from_json(self, rec):
        s = rec["set"]
        self.n_json += 1
        if s != self.last_json + 1:
            self.order_breaks += 1
            self.note("JSON record for set %d after set %d" % (s, self.last_json))
        self.last_json = s
        self.dup_json += self._mark(self.json, s, "JSON")

    def from_bus(self, st):
        s = st.get_value("set")
        self.n_bus += 1
        self.dup_bus += self._mark(self.bus, s, "bus")

    def check(self):
        """Problems as text (empty: every set once, both ways)."""
        bad = []
        missing_json = self.json.count(0)
        missing_bus = self.bus.count(0)
        if self.n_json != self.n or missing_json:
            first = self.json.find(0)
            bad.append("%d JSON records for %d sets, %d sets without one (first: %d)" % (
                self.n_json, self.n, missing_json, first))
        if self.n_bus != self.n or missing_bus:
            bad.append("%d bus messages for %d sets, %d sets without one (first: %d)" % (
                self.n_bus, self.n, missing_bus, self.bus.find(0)))
        if self.n and not self.json[self.n - 1]:
            bad.append("no record for the last set before EOS (%d)" % (self.n - 1))
        if self.dup_json or self.dup_bus:
            bad.append("%d JSON and %d bus records emitted twice" % (self.dup_json, self.dup_bus))
        if self.order_breaks:
            bad.append("%d JSON records out of order" % self.order_breaks)
        if bad:
            bad += self.problems
        return bad


def verdict(name, problems, figures):
    status = "FAIL" if problems else "PASS"
    print("%s %s: %s" % (status, name, figures), flush=True)
    for p in problems:
        print("  %s: %s" % (name, p), flush=True)
    return 1 if problems else 0


# --- sets: every-set records, 10^5 sets ------------------------------------

def soak_sets(args, wd):
    n = args.n
    ledger = SetLedger(n)
    line = "mcvolume name=m rig=%s points=%d ! appsink name=out" % (args.rig, args.points)
    for c in range(CAMERAS):
        line += " %s ! m.sink_%d" % (scene_line(args.rig, c, "output=mask num-buffers=%d" % n), c)
    pipe = Gst.parse_launch(line)
    json_sink(pipe, "out", ledger.from_json)
    mon = Monitor()
    pump = Pump(pipe, mon, ledger.from_bus)
    mon.sample(0)
    t0 = time.monotonic()
    set_state(pipe, Gst.State.PLAYING, wd, "NULL -> PLAYING")
    pump.run("set %d" % ledger.n_json, lambda: ledger.n_json)
    wall = time.monotonic() - t0
    mon.sample(ledger.n_json)
    set_state(pipe, Gst.State.NULL, wd, "PLAYING -> NULL at EOS")
    problems = ledger.check()
    if not pump.eos:
        problems.append("no EOS")
    s = finish(mon, max(1, n // 10), "sets", args, problems)
    figures = ("%d sets, %d JSON records, %d bus messages, last set %d, %.0f sets/s "
               "(%.0f after warm-up); warm-up %d sets; %s; %s") % (
        n, ledger.n_json, ledger.n_bus, ledger.last_json, n / wall, s["rate"], max(1, n // 10),
        describe(s), pump.warning_text())
    return verdict("sets", problems, figures)


# --- segment: silhouettesegment with an empty-belt reference ---------------

def soak_segment(args, wd):
    frames = args.n
    per_cam = frames // CAMERAS
    tmp = tempfile.mkdtemp(prefix="mcv-soak-segment-")
    for c in range(CAMERAS):
        gst_launch("%s ! videoconvert ! pngenc ! filesink location=%s/empty%d.png" % (
            scene_line(args.rig, c, "style=realistic output=background num-buffers=1"), tmp, c),
            "rendering the empty belt of camera %d" % c)
    ledger = SetLedger(per_cam)
    # Every frame segmented is a view of its set's record: the records'
    # views add up to the frames (no pad probe: a Python call per buffer
    # would weigh on the very memory measured).
    boxes = {"first": None, "differ": 0, "incomplete": 0, "views": 0}

    def on_json(rec):
        ledger.from_json(rec)
        boxes["views"] += rec["views"]
        if boxes["first"] is None:
            boxes["first"] = rec["box"]
        elif rec["box"] != boxes["first"]:
            boxes["differ"] += 1
        if not rec["complete"] or rec["missing"]:
            boxes["incomplete"] += 1

    line = "mcvolume name=m rig=%s points=%d ! appsink name=out" % (args.rig, args.points)
    for c in range(CAMERAS):
        line += (" %s ! video/x-raw,format=I420 ! silhouettesegment "
                 "background=%s/empty%d.png ! m.sink_%d") % (
            scene_line(args.rig, c, "style=realistic num-buffers=%d" % per_cam), tmp, c, c)
    pipe = Gst.parse_launch(line)
    json_sink(pipe, "out", on_json)
    mon = Monitor()
    pump = Pump(pipe, mon, ledger.from_bus)
    mon.sample(0)
    t0 = time.monotonic()
    set_state(pipe, Gst.State.PLAYING, wd, "NULL -> PLAYING", limit=120)
    pump.run("frame %d" % boxes["views"], lambda: boxes["views"])
    wall = time.monotonic() - t0
    mon.sample(boxes["views"])
    set_state(pipe, Gst.State.NULL, wd, "PLAYING -> NULL at EOS")
    for name in os.listdir(tmp):
        os.unlink(os.path.join(tmp, name))
    os.rmdir(tmp)
    problems = ledger.check()
    if boxes["views"] != CAMERAS * per_cam:
        problems.append("%d frames segmented and measured, %d pushed" % (boxes["views"],
                                                                       CAMERAS * per_cam))
    if boxes["differ"]:
        problems.append("%d records with another box than the first: the same frames "
                        "segmented differently" % boxes["differ"])
    if boxes["incomplete"]:
        problems.append("%d records not complete or with a view missing" % boxes["incomplete"])
    warm = max(1, frames // 10)
    s = finish(mon, warm, "frames", args, problems)
    figures = ("%d frames (%d cameras x %d, realistic I420 vs the empty belt), %d records, "
               "every box the same: %s, %.0f frames/s (%.0f after warm-up); warm-up %d "
               "frames; %s; %s") % (
        boxes["views"], CAMERAS, per_cam, ledger.n_json, "yes" if not boxes["differ"] else "no",
        boxes["views"] / wall, s["rate"], warm, describe(s), pump.warning_text())
    return verdict("segment", problems, figures)


# --- objects: trigger=per-object on an endless belt ------------------------
#
# mcvscenesrc renders `count` objects by testing every pixel's ray against
# every object, so a belt of 10^3 balls cannot be rendered as one scene.
# The belt here is periodic instead: balls of radius 30 mm, SPACING apart,
# moved STEP per frame (600 mm/s at 30 fps), the first starting at X0,
# outside every camera's view. Frames 0 .. LEAD-1 are the belt filling up;
# from LEAD on the scene repeats every PERIOD frames (the ball in front has
# left every view, the one behind has not entered any), which the script
# checks: frame LEAD + PERIOD renders byte for byte as frame LEAD. So frame
# f >= LEAD is frame LEAD + (f - LEAD) % PERIOD, and ball k stands at
# x = X0 + STEP f - SPACING k. Those frames are pushed by appsrc.
#
# With N balls the run has 10 N + 13 frames: ball N-1 ends fully in view
# (x = 100 mm, near the rig centre), so its record is made at EOS, and
# ball N ends at x = -100 mm, in the top view but never fully: one record
# with complete false. Each record is matched to its ball by its box and
# its set (the box centre is where ball k stood at the record's pts).

X0, STEP, SPACING, RADIUS = -340.0, 20.0, 200.0, 30.0
LEAD, PERIOD, RENDERED = 42, 10, 7


def soak_objects(args, wd):
    n = args.n
    frames = 10 * n + 13
    tmp = tempfile.mkdtemp(prefix="mcv-soak-belt-")
    props = ("output=mask belt-speed=%g count=%d spacing=%g radius=%g "
             "position=<%.1f,-50.0,%.1f> num-buffers=%d") % (
        STEP * FPS, RENDERED, SPACING, RADIUS, X0, RADIUS, LEAD + PERIOD + 1)
    for c in range(CAMERAS):
        os.mkdir("%s/c%d" % (tmp, c))
        gst_launch("%s ! video/x-raw,format=GRAY8,framerate=%d/1 ! multifilesink "
                   "location=%s/c%d/%%05d.gray" % (scene_line(args.rig, c, props), FPS, tmp, c),
                   "rendering the belt for camera %d" % c)
    frame_data = [[None] * (LEAD + PERIOD) for _ in range(CAMERAS)]
    for c in range(CAMERAS):
        for f in range(LEAD + PERIOD + 1):
            path = "%s/c%d/%05d.gray" % (tmp, c, f)
            with open(path, "rb") as fh:
                data = fh.read()
            os.unlink(path)
            if f < LEAD + PERIOD:
                frame_data[c][f] = Gst.Buffer.new_wrapped(data)
            elif data != frame_data[c][LEAD].extract_dup(0, len(data)):
                raise SoakFailure("camera %d: frame %d is not frame %d: the belt is not "
                                  "periodic" % (c, f, LEAD))
        os.rmdir("%s/c%d" % (tmp, c))
    os.rmdir(tmp)

    caps = "video/x-raw,format=GRAY8,width=%d,height=%d,framerate=%d/1" % (WIDTH, HEIGHT, FPS)
    line = ("mcvolume name=m rig=%s points=%d trigger=per-object ! appsink name=out" % (
        args.rig, args.points))
    for c in range(CAMERAS):
        line += (" appsrc name=cam%d caps=%s format=time block=true max-bytes=%d ! m.sink_%d"
                 % (c, caps, 3 * WIDTH * HEIGHT, c))
    pipe = Gst.parse_launch(line)
    srcs = [pipe.get_by_name("cam%d" % c) for c in range(CAMERAS)]

    seen = bytearray(n + 2)  # records per ball, from 0 to N (N: the partial one)
    ids = bytearray(n + 64)
    st = {"complete": 0, "partial": 0, "records": 0, "bus": 0, "bad_id": 0, "dup_id": 0,
          "dup_set": 0, "unmatched": 0, "worst_residual": 0.0, "eos_record": False,
          "problems": []}

    def note(text):
        if len(st["problems"]) < 5:
            st["problems"].append(text)

    def on_json(rec):
        st["records"] += 1
        oid = rec["object-id"]
        if oid is None or not 0 <= oid < len(ids):
            st["bad_id"] += 1
            note("record with object-id %r" % (oid,))
        else:
            ids[oid] = min(255, ids[oid] + 1)
            if ids[oid] > 1:
                st["dup_id"] += 1
                note("object-id %d emitted %d times" % (oid, ids[oid]))
        sets = rec.get("sets") or []
        if len(set(sets)) != len(sets):
            st["dup_set"] += 1
            note("object-id %r lists a set twice: %s" % (oid, sets))
        if frames - 1 in sets:
            st["eos_record"] = True
        if rec["complete"]:
            f = Gst.util_uint64_scale_round(rec["pts"], FPS, Gst.SECOND)
            box = rec["box"]
            centre = 0.5 * (box[0] + box[1])
            k = round((X0 + STEP * f - centre) / SPACING)
            residual = abs(X0 + STEP * f - SPACING * k - centre)
            st["worst_residual"] = max(st["worst_residual"], residual)
            if residual > 10 or not 0 <= k < n:
                st["unmatched"] += 1
                note("complete record (object-id %r, pts %d, box x %.1f..%.1f) matches no "
                     "ball fully in view" % (oid, rec["pts"], box[0], box[1]))
                return
            st["complete"] += 1
        else:
            # Only ball N is never fully in view, and it is in view at EOS.
            if frames - 1 not in sets:
                st["unmatched"] += 1
                note("incomplete record (object-id %r, sets %s, note %r) not of the ball "
                     "entering at EOS" % (oid, sets, rec.get("note")))
                return
            k = n
            st["partial"] += 1
        seen[k] = min(255, seen[k] + 1)
        if seen[k] > 1:
            note("ball %d reported %d times (object-id %r)" % (k, seen[k], oid))

    def on_bus(s):
        st["bus"] += 1

    json_sink(pipe, "out", on_json)

    def feed():
        for f in range(frames):
            pts = Gst.util_uint64_scale(f, Gst.SECOND, FPS)
            duration = Gst.util_uint64_scale(f + 1, Gst.SECOND, FPS) - pts
            src_frame = f if f < LEAD else LEAD + (f - LEAD) % PERIOD
            for c in range(CAMERAS):
                buf = frame_data[c][src_frame].copy()  # shares the frame's memory
                buf.pts = pts
                buf.duration = duration
                buf.offset = f
                if srcs[c].push_buffer(buf) != Gst.FlowReturn.OK:
                    return
            if f == LEAD:  # the lead-in frames are not needed again
                for c in range(CAMERAS):
                    for i in range(LEAD):
                        frame_data[c][i] = None
        for s in srcs:
            s.end_of_stream()

    mon = Monitor()
    pump = Pump(pipe, mon, on_bus)
    mon.sample(0)
    t0 = time.monotonic()
    feeder = threading.Thread(target=feed, daemon=True)
    set_state(pipe, Gst.State.PLAYING, wd, "NULL -> PLAYING", started=feeder.start)
    pump.run("ball %d" % st["records"], lambda: st["records"], stall=120)
    wall = time.monotonic() - t0
    mon.sample(st["records"])
    set_state(pipe, Gst.State.NULL, wd, "PLAYING -> NULL at EOS")
    feeder.join(5)

    problems = list()
    missing = [k for k in range(n) if seen[k] == 0]
    twice = [k for k in range(n + 1) if seen[k] > 1]
    if missing:
        problems.append("%d of %d balls fully in view without a record (first: %s)" % (
            len(missing), n, missing[:5]))
    if twice:
        problems.append("%d balls with more than one record (first: %s)" % (len(twice),
                                                                           twice[:5]))
    if seen[n] != 1:
        problems.append("ball %d (in the top view at EOS, never fully): %d records, "
                        "expected 1 with complete false" % (n, seen[n]))
    if not st["eos_record"]:
        problems.append("no record of a ball still in view at EOS")
    if st["bus"] != st["records"]:
        problems.append("%d bus messages for %d JSON records" % (st["bus"], st["records"]))
    for key, text in (("bad_id", "records without a valid object-id"),
                      ("dup_id", "object-ids emitted twice"),
                      ("dup_set", "records listing a set twice"),
                      ("unmatched", "records of no ball")):
        if st[key]:
            problems.append("%d %s" % (st[key], text))
    if not pump.eos:
        problems.append("no EOS")
    if problems:
        problems += st["problems"]
    warm = max(1, n // 10)
    s = finish(mon, warm, "records", args, problems)
    figures = ("%d balls on the belt in %d sets: %d records (%d complete, one per ball; "
               "%d of the ball entering at EOS), %d bus messages, box-to-ball residual "
               "<= %.2f mm, %.1f sets/s, %.2f balls/s after warm-up; warm-up %d records; "
               "%s; %s") % (
        n, frames, st["records"], st["complete"], st["partial"], st["bus"],
        st["worst_residual"], frames / wall, s["rate"], warm, describe(s), pump.warning_text())
    return verdict("objects", problems, figures)


# --- cycles: NULL -> PLAYING -> NULL of a five-camera line -----------------

def soak_cycles(args, wd):
    n = args.n
    k = args.frames
    tmp = tempfile.mkdtemp(prefix="mcv-soak-cycles-")
    for c in range(CAMERAS):
        gst_launch("%s ! videoconvert ! pngenc ! filesink location=%s/empty%d.png" % (
            scene_line(args.rig, c, "output=background num-buffers=1"), tmp, c),
            "rendering the empty belt of camera %d" % c)
    line = "mcvolume name=m rig=%s points=%d ! appsink name=out" % (args.rig, args.points)
    for c in range(CAMERAS):
        line += " %s ! silhouettesegment background=%s/empty%d.png ! m.sink_%d" % (
            scene_line(args.rig, c, "output=mask num-buffers=%d" % k), tmp, c, c)
    pipe = Gst.parse_launch(line)
    cyc = {"sets": [], "bus": 0}
    lock = threading.Lock()

    def on_json(rec):
        with lock:
            cyc["sets"].append(rec["set"])

    def on_bus(s):
        cyc["bus"] += 1

    json_sink(pipe, "out", on_json)
    mon = Monitor(interval=1e9)  # sampled once per cycle, in NULL
    mon.sample(0)
    problems = []
    first_sets = set()
    for i in range(n):
        with lock:
            cyc["sets"] = []
        cyc["bus"] = 0
        pump = Pump(pipe, None, on_bus)
        set_state(pipe, Gst.State.PLAYING, wd, "cycle %d: NULL -> PLAYING" % i)
        if i % 2 == 0:  # to the end of the stream: every set measured
            pump.run("cycle %d: set %d" % (i, len(cyc["sets"])), lambda: len(cyc["sets"]),
                     stall=30)
            with lock:
                got = list(cyc["sets"])
            if not pump.eos:
                problems.append("cycle %d: no EOS" % i)
            expect = list(range(got[0], got[0] + k)) if got else []
            if len(got) != k or got != expect:
                problems.append("cycle %d: %d records for %d sets (sets %s)" % (
                    i, len(got), k, got[:12]))
            if cyc["bus"] != len(got):
                problems.append("cycle %d: %d bus messages for %d JSON records" % (
                    i, cyc["bus"], len(got)))
            if got:
                first_sets.add(got[0])
        else:  # stopped while measuring
            pump.run("cycle %d: first record" % i, lambda: len(cyc["sets"]),
                     until=lambda: len(cyc["sets"]) > 0, stall=30)
        set_state(pipe, Gst.State.NULL, wd, "cycle %d: PLAYING -> NULL" % i)
        mon.sample(i + 1)
        if len(problems) > 8:
            break
    for name in os.listdir(tmp):
        os.unlink(os.path.join(tmp, name))
    os.rmdir(tmp)
    warm = min(n - 1, max(10, n // 5))
    s = finish(mon, warm, "cycles", args, problems)
    numbering = ("sets numbered from %s on each run" % "/".join(str(x) for x in sorted(first_sets))
                 if len(first_sets) <= 2 else "sets numbered on from run to run")
    figures = ("%d cycles NULL -> PLAYING -> NULL (even: %d sets to EOS, all checked; odd: "
               "to NULL at the first record, while measuring); %s; sampled in NULL after "
               "each cycle, warm-up %d cycles; %s") % (n, k, numbering, warm, describe(s))
    return verdict("cycles", problems, figures)


# --- seeks: flushing seeks on a replayed recording -------------------------

def soak_seeks(args, wd):
    n = args.n
    tmp = tempfile.mkdtemp(prefix="mcv-soak-seeks-")
    mkv = os.path.join(tmp, "run.mkv")
    here = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    tolerance = 99000000  # live synthetic cameras: phases within one frame at 10 fps
    r = subprocess.run([os.path.join(here, "pipelines", "record.sh"), "--synthetic",
                        "--rig", args.rig, "--format", "GRAY8", "--frames", str(args.frames),
                        "--points", str(args.points), "--latency", "3000000000",
                        "--measure", "sync-tolerance=%d" % tolerance, mkv],
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0 or not os.path.exists(mkv):
        raise SoakFailure("pipelines/record.sh --synthetic failed: %s" % r.stderr[-400:])
    line = ("filesrc location=%s ! matroskademux name=d mcvolume name=m rig=%s points=%d "
            "sync-tolerance=%d ! appsink name=out") % (mkv, args.rig, args.points, tolerance)
    for c in range(CAMERAS):
        line += (" d.video_%d ! queue max-size-buffers=16 max-size-bytes=0 max-size-time=0 "
                 "! decodebin ! videoconvert ! silhouettesegment ! m.sink_%d") % (c, c)
    pipe = Gst.parse_launch(line)
    lock = threading.Lock()
    ep = {"seqnum": None, "pts": [], "sets": [], "flush_stops": 0, "bus": 0}

    def on_json(rec):
        with lock:
            ep["pts"].append(rec["pts"])
            ep["sets"].append(rec["set"])

    def on_bus(s):
        ep["bus"] += 1

    def on_event(pad, info):
        ev = info.get_event()
        if ev.type == Gst.EventType.FLUSH_STOP:
            with lock:
                if ev.get_seqnum() == ep["seqnum"]:
                    ep["flush_stops"] += 1
                    ep["pts"] = []
                    ep["sets"] = []
        return Gst.PadProbeReturn.OK

    sink = json_sink(pipe, "out", on_json)
    sink.get_static_pad("sink").add_probe(Gst.PadProbeType.EVENT_FLUSH, on_event)
    mon = Monitor(interval=1e9)
    pump = Pump(pipe, None, on_bus)
    set_state(pipe, Gst.State.PLAYING, wd, "replay: NULL -> PLAYING", limit=60)
    ep["seqnum"] = -1
    pump.run("replay from the start: record %d" % len(ep["pts"]), lambda: len(ep["pts"]))
    with lock:
        ref = list(ep["pts"])
    problems = []
    if len(ref) != args.frames or sorted(set(ref)) != ref:
        problems.append("replay from the start: %d records, %d distinct, for %d recorded "
                        "sets" % (len(ref), len(set(ref)), args.frames))
    if len(ref) < 4:
        raise SoakFailure("replay from the start gave %d records: %s" % (len(ref),
                                                                       "; ".join(problems)))
    index = {p: i for i, p in enumerate(ref)}
    mon.sample(0)
    for i in range(n):
        j = 1 + (7 * i) % (len(ref) - 2)
        target = ref[j] - 50 * Gst.MSECOND  # between set j-1 and set j
        pump = Pump(pipe, None, on_bus)
        ev = Gst.Event.new_seek(1.0, Gst.Format.TIME, Gst.SeekFlags.FLUSH | Gst.SeekFlags.KEY_UNIT,
                                Gst.SeekType.SET, target, Gst.SeekType.NONE, 0)
        with lock:
            ep["seqnum"] = ev.get_seqnum()
            ep["flush_stops"] = 0
            ep["pts"] = []
            ep["sets"] = []
        ep["bus"] = 0
        wd.arm(30, "seek %d (to set %d)" % (i, j))
        ok = pipe.send_event(ev)
        wd.disarm()
        if not ok:
            problems.append("seek %d (to set %d): refused" % (i, j))
            break
        to_eos = i % 2 == 1
        want = len(ref) - j if to_eos else 2
        pump.run("seek %d (to set %d): record %d" % (i, j, len(ep["pts"])),
                 lambda: len(ep["pts"]), until=lambda: not to_eos and len(ep["pts"]) >= want,
                 stall=30)
        with lock:
            got = list(ep["pts"])
            sets = list(ep["sets"])
            flushes = ep["flush_stops"]

        where = [index.get(p, -1) for p in got]
        if -1 in where:
            problems.append("seek %d (to set %d): a record at pts %d, no set's" % (
                i, j, got[where.index(-1)]))
        elif not where:
            problems.append("seek %d (to set %d): no record" % (i, j))
        else:
            if where != list(range(where[0], where[0] + len(where))):
                problems.append("seek %d (to set %d): records of sets %s: not one after "
                                "the other" % (i, j, where[:12]))
            if abs(where[0] - j) > 1:
                problems.append("seek %d (to set %d): first record of set %d" % (
                    i, j, where[0]))
            if to_eos and where[-1] != len(ref) - 1:
                problems.append("seek %d (to set %d): to EOS, last record of set %d, not "
                                "%d" % (i, j, where[-1], len(ref) - 1))
            if len(set(sets)) != len(sets):
                problems.append("seek %d: the same set field twice: %s" % (i, sets))
        if to_eos and not pump.eos:
            problems.append("seek %d (to set %d): no EOS" % (i, j))
        if flushes != 1:
            problems.append("seek %d: %d flush-stops reached the sink" % (i, flushes))
        if to_eos:  # sampled at EOS only, every queue drained
            mon.sample(i + 1)
        if len(problems) > 8:
            break
    set_state(pipe, Gst.State.NULL, wd, "replay: PLAYING -> NULL")
    os.unlink(mkv)
    os.rmdir(tmp)
    warm = min(n - 1, max(10, n // 5))
    s = finish(mon, warm, "seeks", args, problems)
    figures = ("%d flushing key-unit seeks on a replayed recording of %d sets (5 GRAY8 "
               "cameras; even: seek again after 2 records, odd: on to EOS, every set "
               "checked); sampled at each EOS, warm-up %d seeks; %s") % (
        n, len(ref), warm, describe(s))
    return verdict("seeks", problems, figures)


SOAKS = {"sets": soak_sets, "segment": soak_segment, "objects": soak_objects,
         "cycles": soak_cycles, "seeks": soak_seeks}


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("soak", choices=sorted(SOAKS))
    p.add_argument("--n", type=int, required=True, help="sets, frames, objects, cycles or seeks")
    p.add_argument("--rig", required=True)
    p.add_argument("--points", type=int, default=2000)
    p.add_argument("--trace", help="write the samples to this file")
    p.add_argument("--frames", type=int, default=8,
                   help="cycles: sets per run; seeks: frames recorded per camera")
    args = p.parse_args()
    Gst.init(None)
    wd = Watchdog(args.soak)
    try:
        sys.exit(SOAKS[args.soak](args, wd))
    except SoakFailure as e:
        print("FAIL %s: %s" % (args.soak, e), flush=True)
        sys.exit(1)


if __name__ == "__main__":
    main()
