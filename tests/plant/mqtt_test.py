#!/usr/bin/env python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
"""mcvmqttsink against a real mosquitto broker, started here on 127.0.0.1 at
a free port with persistence on, and a subscriber with a persistent session.

  mqtt_test.py outage   five live cameras -> mcvolume -> mcvmqttsink; the
                        broker is stopped mid-run for several seconds and
                        started again: every record arrives, in order, a
                        QoS 1 repeat identical to the record it repeats.
  mqtt_test.py restart  a pipeline ends with the broker down (its records
                        stay in the spool); a second one, with the broker up,
                        delivers the spool first, then its own records.
  mqtt_test.py crash    the broker frozen (SIGSTOP) so that records sent stay
                        unacknowledged, the pipeline killed (SIGKILL): the next
                        run sends those records again, first, then its own.
  mqtt_test.py lanes    two lanes (two gst-launch processes, two topics) to
                        one broker, docs/examples/plant-subscriber.sh writing
                        both into one SQLite table.
  mqtt_test.py secure   a broker that takes TLS only (a certificate of a CA
                        made here) and a user with a password: the sink with
                        ca-file, username and password-file delivers every
                        record; with a wrong password it delivers none, and
                        keeps them all in its spool.
  mqtt_test.py errors   a bad spool path, an unreadable password file and a
                        TLS file that is not PEM each fail the state change
                        with an error naming the property and the file; an
                        unreachable broker does not.

Every wait polls for its condition with a generous limit (a loaded 2-core
machine); no assertion is on timing. Needs MCV_SOURCE_ROOT and the plugin
environment of tests/meson.build.
"""
import json
import os
import shlex
import shutil
import signal
import socket
import sqlite3
import subprocess
import sys
import tempfile
import time

SRC = os.environ.get("MCV_SOURCE_ROOT", os.path.join(os.path.dirname(__file__), "..", ".."))
RIG = os.path.join(SRC, "calibration", "rig", "default-rig.yml")


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def wait_for(cond, limit, what):
    deadline = time.monotonic() + limit
    while time.monotonic() < deadline:
        if cond():
            return
        time.sleep(0.2)
    fail("gave up after %d s waiting for %s" % (limit, what))


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def port_open(port):
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=1):
            return True
    except OSError:
        return False


class Broker:
    """mosquitto on 127.0.0.1:port, persistence on (a persistent session's
    queue survives a restart), no limit on the queue of an absent client."""

    def __init__(self, tmp, port, listener_conf="allow_anonymous true\n"):
        self.port, self.dir, self.proc = port, tmp, None
        self.conf = os.path.join(tmp, "mosquitto.conf")
        import getpass
        with open(self.conf, "w") as f:
            f.write("listener %d 127.0.0.1\n" % port)
            f.write(listener_conf)
            f.write("persistence true\n")
            f.write("persistence_location %s/\n" % tmp)
            f.write("max_queued_messages 0\n")
            # Run as root, mosquitto would drop to the user 'mosquitto' and
            # could not write its database here.
            f.write("user %s\n" % getpass.getuser())

    def start(self):
        log = open(os.path.join(self.dir, "mosquitto.log"), "a")
        self.proc = subprocess.Popen(["mosquitto", "-c", self.conf], stdout=log, stderr=log)
        wait_for(lambda: port_open(self.port) or self.proc.poll() is not None, 60, "the broker")
        if self.proc.poll() is not None:
            fail("mosquitto exited %d; its log:\n%s" % (self.proc.returncode,
                                                       open(log.name).read()))

    def stop(self):
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)  # saves its database on the way out
            self.proc.wait(60)
        self.proc = None


class Subscriber:
    """mosquitto_sub -c (a persistent session, QoS 1): every message a line
    of out, line-buffered (stdbuf: mosquitto_sub's stdout is a stdio
    stream). Started again if it ever exits (it reconnects by itself)."""

    def __init__(self, tmp, port, topic, name="sub", options=()):
        self.port, self.topic, self.options = port, topic, list(options)
        self.id = "mcv-test-" + name
        self.out = os.path.join(tmp, name + ".out")
        self.proc = None

    def start(self):
        f = open(self.out, "a")
        self.proc = subprocess.Popen(
            ["stdbuf", "-oL", "mosquitto_sub", "-h", "127.0.0.1", "-p", str(self.port), "-t", self.topic, "-q", "1",
             "-c", "-i", self.id] + self.options, stdout=f, stderr=subprocess.DEVNULL)

    def ensure(self):
        if self.proc.poll() is not None:
            self.start()

    def lines(self):
        with open(self.out) as f:
            return [l.rstrip("\n") for l in f if l.strip()]

    def subscribed(self):
        """Waits until a probe published now comes back: the session holds."""
        probe = "probe-%d" % time.monotonic_ns()
        def back():
            self.ensure()
            subprocess.run(["mosquitto_pub", "-h", "127.0.0.1", "-p", str(self.port), "-t",
                            self.topic, "-q", "1", "-m", probe] + self.options,
                           stderr=subprocess.DEVNULL)
            time.sleep(0.5)
            return probe in self.lines()
        wait_for(back, 60, "the subscriber")

    def records(self):
        return [l for l in self.lines() if not l.startswith("probe-")]

    def stop(self):
        if self.proc and self.proc.poll() is None:
            self.proc.terminate()
            self.proc.wait(30)


def has_property(element, name):
    out = subprocess.run(["gst-inspect-1.0", element], capture_output=True, text=True).stdout
    return any(l.strip().startswith(name + " ") for l in out.splitlines())


def launch_line(sink, frames, live, extra_mcv="", radius=36.8, ref=None):
    """mcvscenesrc x 5 -> silhouettesegment -> mcvolume -> mcvmqttsink (and a
    copy of every record into ref, the reference of what was published)."""
    line = "mcvolume name=mcv rig=%s points=4000 %s ! " % (shlex.quote(RIG), extra_mcv)
    if ref:
        line += "tee name=t ! queue ! %s t. ! queue ! filesink location=%s " % (
            sink, shlex.quote(ref))
    else:
        line += sink + " "
    for cam in range(5):
        line += ("mcvscenesrc camera=%d radius=%s num-buffers=%d is-live=%s ! "
                 "video/x-raw,framerate=5/1 ! silhouettesegment ! mcv.sink_%d " %
                 (cam, radius, frames, "true" if live else "false", cam))
    return line


def gst_launch(line, log):
    return subprocess.Popen(["gst-launch-1.0", "-e"] + shlex.split(line),
                            stdout=log, stderr=subprocess.STDOUT)


def run_to_end(tmp, name, line, what):
    """Runs the launch line to its end, its output in TMP/NAME.log; fails
    unless it exits 0. Returns the output."""
    path = os.path.join(tmp, name + ".log")
    with open(path, "w") as log:
        pipe = gst_launch(line, log)
        pipe.wait(600)
    with open(path) as log:
        out = log.read()
    if pipe.returncode != 0:
        fail("%s exited %d:\n%s" % (what, pipe.returncode, out))
    return out


def record_key(text):
    r = json.loads(text)
    return ("id", r["id"]) if "id" in r else ("set", r["set"])


def check_delivery(published, received, what):
    """Every published record received, the first receipts in the published
    order, every repeat identical to its first receipt. Returns the count
    of repeats."""
    by_key = {}
    first = []
    repeats = 0
    for text in received:
        k = record_key(text)
        if k in by_key:
            if by_key[k] != text:
                fail("%s: record %s received twice with different contents:\n%s\n%s" %
                     (what, k, by_key[k], text))
            repeats += 1
            continue
        by_key[k] = text
        first.append(text)
    pub_keys = [record_key(t) for t in published]
    if len(set(pub_keys)) != len(pub_keys):
        fail("%s: the published records' keys are not unique" % what)
    lost = [k for k in pub_keys if k not in by_key]
    if lost:
        fail("%s: %d of %d records lost, first %s" % (what, len(lost), len(pub_keys), lost[0]))
    extra = [record_key(t) for t in first if record_key(t) not in set(pub_keys)]
    if extra:
        fail("%s: received %d records never published, first %s" % (what, len(extra), extra[0]))
    if first != published:
        for i, (a, b) in enumerate(zip(first, published)):
            if a != b:
                fail("%s: out of order at record %d: got %s, published %s" %
                     (what, i, record_key(a), record_key(b)))
        fail("%s: the records differ from those published" % what)
    return repeats


def read_lines(path):
    with open(path) as f:
        return [l.rstrip("\n") for l in f if l.strip()]


def spool_count(path):
    db = sqlite3.connect(path)
    try:
        return db.execute("SELECT count(*) FROM spool").fetchone()[0]
    finally:
        db.close()


def case_outage(tmp):
    port = free_port()
    broker = Broker(tmp, port)
    broker.start()
    sub = Subscriber(tmp, port, "plant/line1/records")
    sub.start()
    sub.subscribed()
    ref = os.path.join(tmp, "published.jsonl")
    spool = os.path.join(tmp, "spool.sqlite")
    sink = ("mcvmqttsink host=127.0.0.1 port=%d topic=plant/line1/records qos=1 "
            "client-id=mcv-test-line1 spool-location=%s drain-timeout=120000000000" %
            (port, shlex.quote(spool)))
    frames = 200  # 40 s of five live cameras at 5 fps
    log = open(os.path.join(tmp, "pipeline.log"), "w")
    pipe = gst_launch(launch_line(sink, frames, True, ref=ref), log)
    try:
        wait_for(lambda: len(sub.records()) >= 10 or pipe.poll() is not None, 240,
                 "the first ten records")
        if pipe.poll() is not None:
            fail("the pipeline ended before the outage:\n" + open(log.name).read())
        before = len(sub.records())
        broker.stop()
        down = time.monotonic()
        # Several seconds down, measured; records made meanwhile go to the spool.
        time.sleep(8)
        spooled = spool_count(spool)
        if pipe.poll() is not None:
            fail("the pipeline ended during the outage (a run shorter than the outage)")
        broker.start()
        outage = time.monotonic() - down
        sub.ensure()
        pipe.wait(600)
    finally:
        if pipe.poll() is None:
            pipe.kill()
    log.close()
    output = open(log.name).read()
    if pipe.returncode != 0:
        fail("gst-launch exited %d:\n%s" % (pipe.returncode, output))
    published = read_lines(ref)
    if len(published) < 30:
        fail("only %d records published" % len(published))
    wait_for(lambda: (sub.ensure() or True) and
             len({record_key(t) for t in sub.records()}) >= len(published), 240,
             "every record at the subscriber")
    time.sleep(1)
    received = sub.records()
    repeats = check_delivery(published, received, "outage")
    left = spool_count(spool)
    if left != 0:
        fail("%d records left in the spool after the broker came back" % left)
    sub.stop()
    broker.stop()
    print("outage: %d records published; broker down %.1f s after %d records had arrived, "
          "%d records in the spool at its restart; %d messages received, %d distinct, "
          "%d QoS 1 repeats (each identical to its first receipt), 0 lost, in order"
          % (len(published), outage, before, spooled, len(received), len(received) - repeats,
             repeats))


def case_restart(tmp):
    port = free_port()
    spool = os.path.join(tmp, "spool.sqlite")
    sink = ("mcvmqttsink host=127.0.0.1 port=%d topic=plant/line1/records qos=1 "
            "spool-location=%s drain-timeout=120000000000" % (port, shlex.quote(spool)))
    # 1. No broker: the pipeline runs, ends, and leaves its records in the spool.
    ref1 = os.path.join(tmp, "run1.jsonl")
    out1 = run_to_end(tmp, "run1", launch_line(sink, 12, False, radius=36.8, ref=ref1),
                      "first run (no broker)")
    run1 = read_lines(ref1)
    left = spool_count(spool)
    if left != len(run1) or left == 0:
        fail("after the run without a broker the spool holds %d records, %d were made" %
             (left, len(run1)))
    if "records not delivered" not in out1 or spool not in out1:
        fail("no bus warning of the records left in the spool:\n" + out1)
    # 2. Broker up, subscriber on; another run (another ball, so that its
    # records differ): the spool's records first, then the new ones.
    broker = Broker(tmp, port)
    broker.start()
    sub = Subscriber(tmp, port, "plant/line1/records")
    sub.start()
    sub.subscribed()
    ref2 = os.path.join(tmp, "run2.jsonl")
    run_to_end(tmp, "run2", launch_line(sink, 12, False, radius=30.0, ref=ref2), "second run")
    run2 = read_lines(ref2)
    published = run1 + run2
    wait_for(lambda: len(set(sub.records())) >= len(published), 240, "every record")
    received = sub.records()
    # Both runs number their sets from 0: the record's text tells them apart
    # (another ball, another volume); with an id the key is the id.
    first, seen, repeats = [], set(), 0
    for t in received:
        if t in seen:
            repeats += 1
            continue
        seen.add(t)
        first.append(t)
    if first != published:
        idx = next((i for i, (a, b) in enumerate(zip(first, published)) if a != b), None)
        fail("restart: the subscriber got %d distinct records, %d published (%d left in the "
             "spool, then %d new); first difference at %s" %
             (len(first), len(published), len(run1), len(run2), idx))
    if "id" in json.loads(run1[0]):
        check_delivery(published, received, "restart")
    if spool_count(spool) != 0:
        fail("records left in the spool after the second run")
    sub.stop()
    broker.stop()
    print("restart: %d records left in the spool by a run without broker, delivered first by "
          "the next run, then its %d; %d repeats, 0 lost, in order" %
          (len(run1), len(run2), repeats))


def spool_records(path):
    db = sqlite3.connect(path)
    try:
        return [bytes(r[0]).decode() for r in
                db.execute("SELECT payload FROM spool ORDER BY seq").fetchall()]
    finally:
        db.close()


def case_crash(tmp):
    """Records sent and not acknowledged when the process dies are sent
    again by the next run, first: the broker is frozen (SIGSTOP) so that
    what the sink sends meanwhile stays unacknowledged, the pipeline is
    killed (SIGKILL), the broker thawed, and another run started."""
    port = free_port()
    broker = Broker(tmp, port)
    broker.start()
    sub = Subscriber(tmp, port, "plant/line1/records")
    sub.start()
    sub.subscribed()
    spool = os.path.join(tmp, "spool.sqlite")
    sink = ("mcvmqttsink host=127.0.0.1 port=%d topic=plant/line1/records qos=1 "
            "spool-location=%s drain-timeout=120000000000" % (port, shlex.quote(spool)))
    log1 = open(os.path.join(tmp, "run1.log"), "w")
    p1 = gst_launch(launch_line(sink, 200, True), log1)
    try:
        wait_for(lambda: len(sub.records()) >= 5 or p1.poll() is not None, 240,
                 "the first five records")
        if p1.poll() is not None:
            fail("the first run ended early:\n" + open(log1.name).read())
        broker.proc.send_signal(signal.SIGSTOP)
        # Records made now are sent into the frozen broker's socket, and
        # none is acknowledged.
        wait_for(lambda: spool_count(spool) >= 5, 240, "five unacknowledged records")
        p1.kill()
        p1.wait(60)
    finally:
        if broker.proc:
            broker.proc.send_signal(signal.SIGCONT)
    log1.close()
    left = spool_records(spool)
    if len(left) < 5:
        fail("only %d records in the spool after the kill" % len(left))
    ref2 = os.path.join(tmp, "run2.jsonl")
    run_to_end(tmp, "run2", launch_line(sink, 6, False, radius=30.0, ref=ref2), "second run")
    run2 = read_lines(ref2)
    want = left + run2
    wait_for(lambda: set(want) <= set(sub.records()), 240, "the spool's and the new records")
    received = sub.records()
    first, seen = [], set()
    for t in received:
        if t not in seen:
            seen.add(t)
            first.append(t)
    order = [t for t in first if t in set(want)]
    if order != want:
        fail("the records left by the killed run and the new ones are not received in the "
             "order spool, then new")
    repeats = len(received) - len(first)
    if "id" in json.loads(left[0]):
        keyed = {}
        for t in received:
            k = record_key(t)
            if keyed.setdefault(k, t) != t:
                fail("record %s received twice with different contents" % (k,))
    if spool_count(spool) != 0:
        fail("records left in the spool after the second run")
    sub.stop()
    broker.stop()
    print("crash: %d records unacknowledged when the pipeline was killed, sent again first by "
          "the next run, then its %d; %d repeats (identical), 0 lost" %
          (len(left), len(run2), repeats))


def case_lanes(tmp):
    port = free_port()
    broker = Broker(tmp, port)
    broker.start()
    db = os.path.join(tmp, "plant.sqlite")
    script = os.path.join(SRC, "docs", "examples", "plant-subscriber.sh")
    sublog = open(os.path.join(tmp, "subscriber.log"), "w")
    subscriber = subprocess.Popen(["bash", script, "--db", db, "--host", "127.0.0.1", "--port",
                                   str(port), "--client-id", "mcv-test-plant"],
                                  stdout=sublog, stderr=subprocess.STDOUT, start_new_session=True)

    def rows():
        if not os.path.exists(db):
            return []
        c = sqlite3.connect(db)
        try:
            return c.execute("SELECT topic, record FROM records ORDER BY rowid").fetchall()
        except sqlite3.OperationalError:
            return []
        finally:
            c.close()

    try:
        # The subscriber's session holds once a probe record lands in the table.
        def probed():
            subprocess.run(["mosquitto_pub", "-h", "127.0.0.1", "-p", str(port), "-t",
                            "plant/probe/records", "-q", "1", "-m",
                            '{"id":"probe-%d","set":-1}' % time.monotonic_ns()])
            time.sleep(0.5)
            return any(t == "plant/probe/records" for t, _ in rows())
        wait_for(probed, 60, "the plant subscriber")
        lane_prop = has_property("mcvolume", "lane-id")
        pipes, refs = [], {}
        for lane in ("line1", "line2"):
            spool = os.path.join(tmp, lane + ".sqlite")
            refs[lane] = os.path.join(tmp, lane + ".jsonl")
            sink = ("mcvmqttsink host=127.0.0.1 port=%d topic=plant/%s/records client-id=%s "
                    "spool-location=%s" % (port, lane, lane, shlex.quote(spool)))
            extra = "lane-id=%s" % lane if lane_prop else ""
            log = open(os.path.join(tmp, lane + ".log"), "w")
            pipes.append((lane, gst_launch(launch_line(sink, 10, False, extra, ref=refs[lane]),
                                           log), log))
        for lane, p, log in pipes:
            p.wait(600)
            log.close()
            if p.returncode != 0:
                fail("lane %s exited %d:\n%s" % (lane, p.returncode, open(log.name).read()))
        want = {lane: read_lines(refs[lane]) for lane in refs}
        total = sum(len(v) for v in want.values())
        wait_for(lambda: len([r for r in rows() if "probe" not in r[0]]) >= total, 240,
                 "both lanes' records in the table")
        got = rows()
        for lane, recs in want.items():
            mine = [r for t, r in got if t == "plant/%s/records" % lane]
            if mine != recs:
                fail("lane %s: the table holds %d records of the lane, %d published, or not in "
                     "their order" % (lane, len(mine), len(recs)))
        if lane_prop:
            c = sqlite3.connect(db)
            lanes = dict(c.execute("SELECT lane, count(*) FROM records WHERE lane != '' "
                                   "AND topic != 'plant/probe/records' GROUP BY lane"))
            c.close()
            if lanes != {lane: len(v) for lane, v in want.items()}:
                fail("the table's lane column counts %s" % lanes)
    finally:
        os.killpg(subscriber.pid, signal.SIGTERM)
        subscriber.wait(30)
        broker.stop()
    print("lanes: %s records of two lanes in one table" %
          " + ".join(str(len(v)) for v in want.values()))


def case_errors(tmp):
    record = os.path.join(tmp, "record.json")
    with open(record, "w") as f:
        f.write('{"volume":208.75,"set":0}\n')

    def run(props, want):
        line = "filesrc location=%s ! text/x-raw,format=utf8 ! mcvmqttsink host=127.0.0.1 " \
               "port=%d %s" % (shlex.quote(record), free_port(), props)
        r = subprocess.run(["gst-launch-1.0"] + shlex.split(line), capture_output=True,
                           text=True, timeout=120)
        out = r.stdout + r.stderr
        if want is None:
            if r.returncode != 0:
                fail("%s: should run (an unreachable broker is no error):\n%s" % (props, out))
            return out
        if r.returncode == 0:
            fail("%s: ran, should fail naming %s" % (props, want))
        for w in want:
            if w not in out:
                fail("%s: the error does not name %r:\n%s" % (props, w, out))
        return out

    missing_dir = os.path.join(tmp, "no-such-folder", "spool.sqlite")
    run("spool-location=" + missing_dir, ["spool-location", missing_dir])
    notdb = os.path.join(tmp, "text.sqlite")
    with open(notdb, "w") as f:
        f.write("plain text, long enough to look like no SQLite header at all\n" * 4)
    run("spool-location=" + notdb, ["spool-location", notdb])
    spool = os.path.join(tmp, "spool.sqlite")
    nopw = os.path.join(tmp, "no-password")
    run("spool-location=%s username=u password-file=%s" % (spool, nopw),
        ["password-file", nopw])
    notpem = os.path.join(tmp, "ca.txt")
    with open(notpem, "w") as f:
        f.write("not a certificate\n")
    run("spool-location=%s ca-file=%s" % (spool, notpem), ["ca-file", notpem])
    run("spool-location=%s ca-file=%s" % (spool, os.path.join(tmp, "none.pem")),
        ["ca-file", "none.pem"])
    # The broker is not there: no error, the record waits in the spool.
    out = run("spool-location=%s drain-timeout=0" % spool, None)
    if spool_count(spool) != 1:
        fail("the record was not spooled with no broker:\n" + out)
    print("errors: each bad file named with its property; no broker is no error")


def make_tls_files(tmp):
    """A CA, and a certificate it signs for the broker at 127.0.0.1 (an IP
    subjectAltName, which libmosquitto checks the host against)."""
    def openssl(*args):
        r = subprocess.run(["openssl"] + list(args), capture_output=True, text=True)
        if r.returncode != 0:
            fail("openssl %s: %s" % (" ".join(args), r.stderr))
    ca_key, ca = os.path.join(tmp, "ca.key"), os.path.join(tmp, "ca.pem")
    key, csr = os.path.join(tmp, "broker.key"), os.path.join(tmp, "broker.csr")
    cert, ext = os.path.join(tmp, "broker.pem"), os.path.join(tmp, "broker.ext")
    openssl("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", ca_key, "-out", ca,
            "-days", "2", "-subj", "/CN=mcv-test-ca")
    openssl("req", "-newkey", "rsa:2048", "-nodes", "-keyout", key, "-out", csr,
            "-subj", "/CN=127.0.0.1")
    with open(ext, "w") as f:
        f.write("subjectAltName=IP:127.0.0.1\n")
    openssl("x509", "-req", "-in", csr, "-CA", ca, "-CAkey", ca_key, "-CAcreateserial",
            "-out", cert, "-days", "2", "-extfile", ext)
    return ca, cert, key


def case_secure(tmp):
    port = free_port()
    ca, cert, key = make_tls_files(tmp)
    users = os.path.join(tmp, "users")
    r = subprocess.run(["mosquitto_passwd", "-c", "-b", users, "line1", "s3cret pass"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        fail("mosquitto_passwd: " + r.stderr)
    broker = Broker(tmp, port, "allow_anonymous false\npassword_file %s\n"
                    "cafile %s\ncertfile %s\nkeyfile %s\n" % (users, ca, cert, key))
    broker.start()
    sub = Subscriber(tmp, port, "plant/line1/records",
                     options=["--cafile", ca, "-u", "line1", "-P", "s3cret pass"])
    sub.start()
    sub.subscribed()
    right, wrong = os.path.join(tmp, "password"), os.path.join(tmp, "wrong-password")
    with open(right, "w") as f:
        f.write("s3cret pass\n")  # the line's end is not part of the password
    with open(wrong, "w") as f:
        f.write("not it\n")

    def sink(password_file, spool):
        return ("mcvmqttsink host=127.0.0.1 port=%d topic=plant/line1/records qos=1 "
                "ca-file=%s username=line1 password-file=%s spool-location=%s "
                "drain-timeout=%d" % (port, shlex.quote(ca), shlex.quote(password_file),
                                      shlex.quote(spool), 120 * 10**9))
    # 1. The right password over TLS: every record arrives, in order.
    spool = os.path.join(tmp, "spool.sqlite")
    ref = os.path.join(tmp, "published.jsonl")
    run_to_end(tmp, "right", launch_line(sink(right, spool), 8, False, ref=ref), "the TLS run")
    published = read_lines(ref)
    if not published:
        fail("the TLS run published no record")
    wait_for(lambda: len({record_key(t) for t in sub.records()}) >= len(published), 240,
             "every record over TLS")
    check_delivery(published, sub.records(), "secure")
    if spool_count(spool) != 0:
        fail("records left in the spool after a delivery over TLS")
    # 2. A wrong password: the broker refuses the sink; nothing is delivered
    # and nothing is lost: every record waits in the spool, and the bus says so.
    spool2 = os.path.join(tmp, "spool2.sqlite")
    ref2 = os.path.join(tmp, "refused.jsonl")
    out = run_to_end(tmp, "wrong", launch_line(sink(wrong, spool2), 4, False, radius=30.0,
                                               ref=ref2), "the run with a wrong password")
    refused = read_lines(ref2)
    if spool_count(spool2) != len(refused) or not refused:
        fail("a wrong password: %d records made, %d in the spool:\n%s" %
             (len(refused), spool_count(spool2), out))
    if "records not delivered" not in out:
        fail("no bus warning of the records left in the spool:\n" + out)
    time.sleep(2)
    if any(t in sub.records() for t in refused):
        fail("a record of the refused sink reached the subscriber")
    sub.stop()
    broker.stop()
    print("secure: %d records over TLS with a password, 0 lost; with a wrong password "
          "0 delivered, %d kept in the spool" % (len(published), len(refused)))


def main():
    if len(sys.argv) != 2 or sys.argv[1] not in ("outage", "restart", "crash", "lanes",
                                                  "secure", "errors"):
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    for tool in ("mosquitto", "mosquitto_sub", "mosquitto_pub", "gst-launch-1.0"):
        if not shutil.which(tool) and not os.path.exists("/usr/sbin/" + tool):
            fail("%s not found (scripts/deps.sh installs mosquitto and mosquitto-clients)" % tool)
    os.environ["PATH"] += ":/usr/sbin"
    tmp = tempfile.mkdtemp(prefix="mcv-mqtt-%s-" % sys.argv[1])
    try:
        globals()["case_" + sys.argv[1]](tmp)
    except SystemExit as e:
        if e.code:
            print("(files kept in %s)" % tmp, file=sys.stderr)
        raise
    shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
