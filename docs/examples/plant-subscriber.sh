#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
#
# The plant side of docs/PLANT.md: subscribes to the records of every lane
# on an MQTT broker and writes them into one SQLite table, one row per
# record, a repeat (QoS 1 is at-least-once) kept once by its "id".
#
#   docs/examples/plant-subscriber.sh --db FILE [--host HOST] [--port PORT]
#                                     [--topic FILTER] [--client-id ID]
#
# --topic is an MQTT filter (default plant/+/records: every lane's topic
# plant/LANE/records); --client-id (default mcv-plant-subscriber) names the
# persistent session, so that records published while the subscriber is
# away are kept by the broker and written when it comes back. The table:
#
#   records(id TEXT PRIMARY KEY, lane TEXT, set_no INTEGER, utc TEXT,
#           volume REAL, topic TEXT, record TEXT)
#
# record is the JSON line as published; the other columns are read from it
# (NULL where the record has no such field). Runs until stopped; needs
# mosquitto_sub (Debian mosquitto-clients) and sqlite3 (Debian sqlite3).
set -euo pipefail

usage() {
  sed -n '5,22p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
}

db="" host=localhost port=1883 topic="plant/+/records" client_id=mcv-plant-subscriber
while [ $# -gt 0 ]; do
  case "$1" in
    --db) db="${2:?--db needs a file}"; shift 2 ;;
    --host) host="${2:?--host needs a name}"; shift 2 ;;
    --port) port="${2:?--port needs a number}"; shift 2 ;;
    --topic) topic="${2:?--topic needs a filter}"; shift 2 ;;
    --client-id) client_id="${2:?--client-id needs an id}"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "plant-subscriber.sh: unknown option '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
[ -n "$db" ] || { echo "plant-subscriber.sh: --db FILE is needed" >&2; usage >&2; exit 2; }
for tool in mosquitto_sub sqlite3; do
  command -v "$tool" >/dev/null ||
    { echo "plant-subscriber.sh: $tool not found (Debian packages mosquitto-clients, sqlite3)" >&2; exit 1; }
done

sqlite3 "$db" >/dev/null <<'SQL'
PRAGMA journal_mode=WAL;
CREATE TABLE IF NOT EXISTS records (
  id TEXT PRIMARY KEY, lane TEXT, set_no INTEGER, utc TEXT, volume REAL,
  topic TEXT, record TEXT NOT NULL);
SQL

# One message a line, "TOPIC PAYLOAD" (a topic has no space, the record no
# newline); each becomes one INSERT, its quotes doubled for SQL, which
# sqlite3 runs as it reads it. stdbuf passes each message on at once
# (mosquitto_sub's output into a pipe is otherwise held in blocks), and the
# shell's read and printf take and give one line at a time.
q="'"
stdbuf -oL mosquitto_sub -h "$host" -p "$port" -t "$topic" -q 1 -c -i "$client_id" -F '%t %p' |
  while IFS= read -r line; do
    t="${line%% *}" r="${line#* }"
    t="${t//$q/$q$q}" r="${r//$q/$q$q}"
    printf '%s\n' "INSERT OR IGNORE INTO records (id, lane, set_no, utc, volume, topic, record)" \
      " SELECT json_extract(r, '$.id'), json_extract(r, '$.lane'), json_extract(r, '$.set')," \
      "  json_extract(r, '$.utc'), json_extract(r, '$.volume'), '$t', r" \
      "  FROM (SELECT '$r' AS r);"
  done |
  sqlite3 "$db"
