// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
/* gst-mcvolume
 *
 * mcvmqttsink: publishes each record to an MQTT broker (libmosquitto),
 * through the SQLite spool of lib/plant/spool.h.
 *
 * Threads: render() (the streaming thread) appends the record to the spool
 * and hands what the window allows to libmosquitto, which never blocks; the
 * network thread of mosquitto_loop_start() connects, reconnects, sends and
 * calls back on_publish when the broker has acknowledged a record, which
 * then leaves the spool. The spool and the table of records in flight are
 * guarded by State::lock.
 */

/**
 * SECTION:element-mcvmqttsink
 * @title: mcvmqttsink
 *
 * Publishes every record of mcvolume (one JSON object per buffer, a
 * trailing newline removed) as one MQTT message on `topic` of the broker at
 * `host`:`port`, with QoS `qos`.
 *
 * No record is lost while the broker cannot be reached: each record is
 * first written to a spool, an SQLite database at `spool-location`, and
 * leaves it only when the broker has acknowledged it (QoS 1 and 2; with
 * QoS 0, when it has been written to the connection). While the broker is
 * down the records wait in the spool, and once it is back they are sent in
 * the order they were made. The spool survives the pipeline: records left in
 * it when a pipeline stops (broker down at the end of the stream, or a
 * crash) are the first sent when a pipeline with the same `spool-location`
 * starts again, before its own records. A record sent whose acknowledgement
 * never came (the connection broke, the process died) is sent again, so
 * delivery is at-least-once: a repeat carries the same bytes (the same `id`
 * and `set`).
 *
 * The spool holds at most `spool-max-bytes` of records. When a record does
 * not fit, the newest is dropped: that record is not stored, the spool
 * keeps the oldest records untouched, and a warning on the bus names the
 * record dropped (its `id`, or else its `set`).
 *
 * A broker that cannot be reached when the element starts is not an error
 * (the records are spooled, and the element keeps trying to connect, every
 * 1 to 8 seconds); losing the broker posts a warning, getting it back an
 * info message. At the end of the stream the element waits, at most
 * `drain-timeout`, for the spool to empty while the broker is connected; if
 * the broker is not connected, or the time runs out, the records stay in the
 * spool and a warning says how many.
 *
 * A spool that cannot be opened or created, a password file that cannot be
 * read, or a TLS file that cannot be read or is not PEM fails the state
 * change with an error naming the property and the file.
 *
 * ## Example launch line
 * |[
 * gst-launch-1.0 -e mcvolume name=mcv rig=calibration/rig/default-rig.yml ! \
 *   mcvmqttsink host=broker.plant port=1883 topic=line1/records qos=1 \
 *   spool-location=/var/lib/mcv/line1.spool \
 *   mcvscenesrc camera=0 num-buffers=30 ! silhouettesegment ! mcv.sink_0 \
 *   mcvscenesrc camera=1 num-buffers=30 ! silhouettesegment ! mcv.sink_1 \
 *   mcvscenesrc camera=2 num-buffers=30 ! silhouettesegment ! mcv.sink_2 \
 *   mcvscenesrc camera=3 num-buffers=30 ! silhouettesegment ! mcv.sink_3 \
 *   mcvscenesrc camera=4 num-buffers=30 ! silhouettesegment ! mcv.sink_4
 * ]| Measures 30 sets of the synthetic ball and publishes the 30 records on
 * line1/records; `mosquitto_sub -h broker.plant -t line1/records` prints
 * them.
 */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include "gstmcvmqttsink.h"

#include <glib/gstdio.h>
#include <mosquitto.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "gstmcvprops.h"
#include "gstmcvutil.h"
#include "plant/spool.h"

GST_DEBUG_CATEGORY_STATIC (gst_mcvmqttsink_debug);
#define GST_CAT_DEFAULT gst_mcvmqttsink_debug

#define DEFAULT_HOST "localhost"
#define DEFAULT_PORT 1883
#define DEFAULT_TOPIC "mcvolume/records"
#define DEFAULT_QOS 1
#define DEFAULT_KEEPALIVE 60
#define DEFAULT_SPOOL_MAX_BYTES (G_GUINT64_CONSTANT (64) * 1024 * 1024)
#define DEFAULT_DRAIN_TIMEOUT (30 * GST_SECOND)

/* Records handed to libmosquitto and not yet acknowledged, at most. */
#define MCV_MQTT_WINDOW 64

namespace {

/* Properties, guarded by the object lock. */
struct Settings
{
  std::string host = DEFAULT_HOST;
  guint port = DEFAULT_PORT;
  std::string topic = DEFAULT_TOPIC;
  guint qos = DEFAULT_QOS;
  std::string client_id;
  std::string username;
  std::string password_file;
  std::string ca_file;
  std::string cert_file;
  std::string key_file;
  guint keepalive = DEFAULT_KEEPALIVE;
  std::string spool_location;
  guint64 spool_max_bytes = DEFAULT_SPOOL_MAX_BYTES;
  guint64 drain_timeout = DEFAULT_DRAIN_TIMEOUT;
};

/* Running state, from start() to stop(); guarded by lock. */
struct State
{
  std::mutex lock;
  std::condition_variable changed;      /* an acknowledgement, a (dis)connect */
  std::unique_ptr < mcv::plant::Spool > spool;
  struct mosquitto *mosq = nullptr;
  std::string topic;
  int qos = DEFAULT_QOS;
  std::string broker;           /* host:port, for messages */
  bool connected = false;
  bool stopping = false;
  bool flushing = false;
  /* mid -> spool sequence number of the records handed to libmosquitto. */
  std::map < int, gint64 > inflight;
  gint64 last_sent = 0;         /* highest sequence number handed over */
  std::string refused;          /* the last CONNACK refusal warned about */
  guint64 dropped = 0;
};

}  // namespace

struct _GstMcVolumeMqttSink
{
  GstBaseSink parent;
  Settings *settings;
  State *state;
};

G_DEFINE_TYPE_WITH_CODE (GstMcVolumeMqttSink, gst_mcvmqttsink, GST_TYPE_BASE_SINK,
    GST_DEBUG_CATEGORY_INIT (gst_mcvmqttsink_debug, "mcvmqttsink", 0,
        "MQTT publisher of records with a local spool"));
GST_ELEMENT_REGISTER_DEFINE_WITH_CODE (mcvmqttsink, "mcvmqttsink", GST_RANK_NONE,
    GST_TYPE_MCVMQTTSINK, mosquitto_lib_init ());

static GstStaticPadTemplate sink_template = GST_STATIC_PAD_TEMPLATE ("sink",
    GST_PAD_SINK, GST_PAD_ALWAYS,
    GST_STATIC_CAPS ("text/x-raw, format = (string) utf8; application/x-json"));

/* ------------------------------------------------------------ properties */

static McvPropertyTable < Settings > &
props (void)
{
  static McvPropertyTable < Settings > table;
  return table;
}

static void
gst_mcvmqttsink_set_property (GObject * object, guint prop_id, const GValue * value,
    GParamSpec * pspec)
{
  GstMcVolumeMqttSink *self = GST_MCVMQTTSINK (object);
  props ().SetProperty (object, *self->settings, prop_id, value, pspec);
}

static void
gst_mcvmqttsink_get_property (GObject * object, guint prop_id, GValue * value,
    GParamSpec * pspec)
{
  GstMcVolumeMqttSink *self = GST_MCVMQTTSINK (object);
  props ().GetProperty (object, *self->settings, prop_id, value, pspec);
}

/* --------------------------------------------------------------- delivery */

/* Hands the spool's next records to libmosquitto while connected and the
 * window has room. Called with st.lock held, from the streaming thread
 * (after an append) and from the network thread (connect, acknowledgement). */
static void
pump_locked (GstMcVolumeMqttSink * self, State & st)
{
  if (!st.connected || !st.mosq || !st.spool)
    return;
  while (st.inflight.size () < MCV_MQTT_WINDOW) {
    std::vector < mcv::plant::SpoolRecord > next;
    try {
      next = st.spool->Peek (st.last_sent, MCV_MQTT_WINDOW - st.inflight.size ());
    } catch (const mcv::plant::SpoolError & e) {
      GST_ELEMENT_ERROR (self, RESOURCE, READ, ("%s", e.what ()), (NULL));
      return;
    }
    if (next.empty ())
      return;
    for (const mcv::plant::SpoolRecord & r : next) {
      int mid = 0;
      const int rc = mosquitto_publish (st.mosq, &mid, st.topic.c_str (),
          (int) r.payload.size (), r.payload.data (), st.qos, false);
      if (rc != MOSQ_ERR_SUCCESS) {
        /* The connection went: the record stays next, for the reconnect. */
        GST_DEBUG_OBJECT (self, "publish of record %" G_GINT64_FORMAT " deferred: %s",
            r.seq, mosquitto_strerror (rc));
        return;
      }
      st.inflight[mid] = r.seq;
      st.last_sent = r.seq;
    }
  }
}

static void
on_connect (struct mosquitto *, void *obj, int rc)
{
  GstMcVolumeMqttSink *self = GST_MCVMQTTSINK (obj);
  State & st = *self->state;
  std::unique_lock < std::mutex > lock (st.lock);
  if (rc != 0) {
    const std::string why = mosquitto_connack_string (rc);
    if (why != st.refused) {
      st.refused = why;
      const std::string broker = st.broker;
      lock.unlock ();
      GST_ELEMENT_WARNING (self, RESOURCE, OPEN_WRITE,
          ("the broker %s refused the connection: %s", broker.c_str (), why.c_str ()),
          ("check 'username', 'password-file' and 'client-id'; records are kept in the "
              "spool"));
    }
    return;
  }
  st.connected = true;
  st.refused.clear ();
  const guint64 waiting = st.spool ? st.spool->Count () : 0;
  const std::string broker = st.broker;
  pump_locked (self, st);
  st.changed.notify_all ();
  lock.unlock ();
  GST_INFO_OBJECT (self, "connected to %s, %" G_GUINT64_FORMAT " records in the spool",
      broker.c_str (), waiting);
  GST_ELEMENT_INFO (self, RESOURCE, OPEN_WRITE,
      ("connected to the broker %s; %" G_GUINT64_FORMAT
          " records in the spool are being delivered", broker.c_str (), waiting), (NULL));
}

static void
on_disconnect (struct mosquitto *, void *obj, int rc)
{
  GstMcVolumeMqttSink *self = GST_MCVMQTTSINK (obj);
  State & st = *self->state;
  std::unique_lock < std::mutex > lock (st.lock);
  const bool was = st.connected;
  st.connected = false;
  if (st.qos == 0) {
    /* libmosquitto keeps no QoS 0 message over a reconnect: all that is
     * still in the spool is sent again. */
    st.inflight.clear ();
    st.last_sent = 0;
  }
  /* QoS 1 and 2: libmosquitto sends the records in flight again when it
   * reconnects, under the same message ids, before anything new. */
  st.changed.notify_all ();
  const bool stopping = st.stopping;
  const std::string broker = st.broker;
  const std::string where = st.spool ? st.spool->Path () : "";
  lock.unlock ();
  if (was && !stopping && rc != 0)
    GST_ELEMENT_WARNING (self, RESOURCE, WRITE,
        ("lost the broker %s; records are kept in the spool '%s' until it is back",
            broker.c_str (), where.c_str ()), ("mosquitto: %s", mosquitto_strerror (rc)));
}

static void
on_publish (struct mosquitto *, void *obj, int mid)
{
  GstMcVolumeMqttSink *self = GST_MCVMQTTSINK (obj);
  State & st = *self->state;
  std::lock_guard < std::mutex > lock (st.lock);
  auto it = st.inflight.find (mid);
  if (it == st.inflight.end () || !st.spool)
    return;
  try {
    st.spool->Remove (it->second);
  } catch (const mcv::plant::SpoolError & e) {
    GST_ELEMENT_ERROR (self, RESOURCE, WRITE, ("%s", e.what ()), (NULL));
  }
  st.inflight.erase (it);
  pump_locked (self, st);
  st.changed.notify_all ();
}

/* ---------------------------------------------------------------- start */

/* A file the element must read: an error naming the property when it
 * cannot. With marker, the file must contain it (a PEM block). */
static bool
read_file (GstMcVolumeMqttSink * self, const char *property, const std::string & path,
    const char *marker, std::string * contents)
{
  gchar *data = nullptr;
  gsize len = 0;
  GError *err = nullptr;
  if (!g_file_get_contents (path.c_str (), &data, &len, &err)) {
    GST_ELEMENT_ERROR (self, RESOURCE, OPEN_READ,
        ("property '%s': cannot read '%s': %s", property, path.c_str (), err->message),
        (NULL));
    g_error_free (err);
    return false;
  }
  std::string text (data, len);
  g_free (data);
  if (marker && text.find (marker) == std::string::npos) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
        ("property '%s': '%s' is not a PEM file (no '%s' in it)", property, path.c_str (),
            marker), (NULL));
    return false;
  }
  if (contents)
    *contents = text;
  return true;
}

/* The spool's file when spool-location is not set: one per topic in the
 * user's cache folder, so that two sinks of different topics never share
 * one. */
static std::string
default_spool_location (const Settings & s)
{
  std::string name = s.topic;
  for (char &c : name)
    if (!g_ascii_isalnum (c) && c != '-' && c != '_')
      c = '_';
  gchar *dir = g_build_filename (g_get_user_cache_dir (), "gst-mcvolume", NULL);
  g_mkdir_with_parents (dir, 0700);
  gchar *file = g_strdup_printf ("mcvmqttsink-%s.sqlite", name.c_str ());
  gchar *path = g_build_filename (dir, file, NULL);
  std::string out = path;
  g_free (path);
  g_free (file);
  g_free (dir);
  return out;
}

static gboolean
gst_mcvmqttsink_start (GstBaseSink * sink)
{
  GstMcVolumeMqttSink *self = GST_MCVMQTTSINK (sink);
  GST_OBJECT_LOCK (self);
  const Settings s = *self->settings;
  GST_OBJECT_UNLOCK (self);
  State & st = *self->state;

  if (s.host.empty ()) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS, ("property 'host' is empty"), (NULL));
    return FALSE;
  }
  if (s.topic.empty () || s.topic.find_first_of ("+#") != std::string::npos) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
        ("property 'topic': '%s' is not a topic to publish on (empty, or with a wildcard + or #)",
            s.topic.c_str ()), (NULL));
    return FALSE;
  }
  std::string password;
  if (!s.password_file.empty ()) {
    if (s.username.empty ()) {
      GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
          ("property 'password-file' is set but 'username' is not"), (NULL));
      return FALSE;
    }
    if (!read_file (self, "password-file", s.password_file, nullptr, &password))
      return FALSE;
    /* The first line is the password. */
    const std::size_t eol = password.find_first_of ("\r\n");
    if (eol != std::string::npos)
      password.erase (eol);
  }
  if (s.cert_file.empty () != s.key_file.empty ()) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
        ("property '%s' is set but '%s' is not: a client certificate needs its key",
            s.cert_file.empty ()? "key-file" : "cert-file",
            s.cert_file.empty ()? "cert-file" : "key-file"), (NULL));
    return FALSE;
  }
  if (!s.cert_file.empty () && s.ca_file.empty ()) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
        ("property 'cert-file' is set but 'ca-file' is not: TLS needs the broker's CA"),
        (NULL));
    return FALSE;
  }
  if (!s.ca_file.empty () && !read_file (self, "ca-file", s.ca_file, "-----BEGIN ", nullptr))
    return FALSE;
  if (!s.cert_file.empty ()
      && !read_file (self, "cert-file", s.cert_file, "-----BEGIN ", nullptr))
    return FALSE;
  if (!s.key_file.empty ()
      && !read_file (self, "key-file", s.key_file, "PRIVATE KEY-----", nullptr))
    return FALSE;

  const std::string location = s.spool_location.empty ()?
      default_spool_location (s) : s.spool_location;
  std::unique_ptr < mcv::plant::Spool > spool;
  try {
    spool.reset (new mcv::plant::Spool (location, s.spool_max_bytes));
  } catch (const mcv::plant::SpoolError & e) {
    GST_ELEMENT_ERROR (self, RESOURCE, OPEN_READ_WRITE,
        ("property 'spool-location': %s", e.what ()), (NULL));
    return FALSE;
  }
  GST_INFO_OBJECT (self, "spool '%s': %" G_GUINT64_FORMAT " records (%" G_GUINT64_FORMAT
      " bytes) left from before", location.c_str (), spool->Count (), spool->Bytes ());

  struct mosquitto *mosq = mosquitto_new (s.client_id.empty ()? NULL : s.client_id.c_str (),
      true, self);
  if (!mosq) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
        ("cannot create the MQTT client (property 'client-id' '%s'): %s",
            s.client_id.c_str (), g_strerror (errno)), (NULL));
    return FALSE;
  }
  int rc = MOSQ_ERR_SUCCESS;
  if (!s.username.empty ())
    rc = mosquitto_username_pw_set (mosq, s.username.c_str (),
        s.password_file.empty ()? NULL : password.c_str ());
  if (rc == MOSQ_ERR_SUCCESS && !s.ca_file.empty ()) {
    rc = mosquitto_tls_set (mosq, s.ca_file.c_str (), NULL,
        s.cert_file.empty ()? NULL : s.cert_file.c_str (),
        s.key_file.empty ()? NULL : s.key_file.c_str (), NULL);
    if (rc != MOSQ_ERR_SUCCESS) {
      GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
          ("TLS files 'ca-file' '%s', 'cert-file' '%s', 'key-file' '%s' refused: %s",
              s.ca_file.c_str (), s.cert_file.c_str (), s.key_file.c_str (),
              mosquitto_strerror (rc)), (NULL));
      mosquitto_destroy (mosq);
      return FALSE;
    }
  }
  if (rc != MOSQ_ERR_SUCCESS) {
    GST_ELEMENT_ERROR (self, RESOURCE, SETTINGS,
        ("property 'username': %s", mosquitto_strerror (rc)), (NULL));
    mosquitto_destroy (mosq);
    return FALSE;
  }
  mosquitto_connect_callback_set (mosq, on_connect);
  mosquitto_disconnect_callback_set (mosq, on_disconnect);
  mosquitto_publish_callback_set (mosq, on_publish);
  mosquitto_reconnect_delay_set (mosq, 1, 8, true);

  {
    std::lock_guard < std::mutex > lock (st.lock);
    st.spool = std::move (spool);
    st.mosq = mosq;
    st.topic = s.topic;
    st.qos = (int) s.qos;
    st.broker = s.host + ":" + std::to_string (s.port);
    st.connected = false;
    st.stopping = false;
    st.flushing = false;
    st.inflight.clear ();
    st.last_sent = 0;
    st.refused.clear ();
    st.dropped = 0;
  }

  /* A broker that is not there is no error: the network thread keeps
   * trying, and the records wait in the spool. */
  rc = mosquitto_connect_async (mosq, s.host.c_str (), (int) s.port, (int) s.keepalive);
  if (rc != MOSQ_ERR_SUCCESS)
    GST_INFO_OBJECT (self, "broker %s:%u not reached yet: %s", s.host.c_str (), s.port,
        rc == MOSQ_ERR_ERRNO ? g_strerror (errno) : mosquitto_strerror (rc));
  rc = mosquitto_loop_start (mosq);
  if (rc != MOSQ_ERR_SUCCESS) {
    GST_ELEMENT_ERROR (self, RESOURCE, FAILED,
        ("cannot start the MQTT network thread: %s", mosquitto_strerror (rc)), (NULL));
    std::lock_guard < std::mutex > lock (st.lock);
    st.mosq = nullptr;
    st.spool.reset ();
    mosquitto_destroy (mosq);
    return FALSE;
  }
  return TRUE;
}

static gboolean
gst_mcvmqttsink_stop (GstBaseSink * sink)
{
  GstMcVolumeMqttSink *self = GST_MCVMQTTSINK (sink);
  State & st = *self->state;
  struct mosquitto *mosq;
  {
    std::lock_guard < std::mutex > lock (st.lock);
    st.stopping = true;
    mosq = st.mosq;
  }
  if (mosq) {
    mosquitto_disconnect (mosq);
    mosquitto_loop_stop (mosq, false);
  }
  std::lock_guard < std::mutex > lock (st.lock);
  if (st.spool && st.spool->Count () > 0)
    GST_INFO_OBJECT (self, "%" G_GUINT64_FORMAT " records stay in the spool '%s'",
        st.spool->Count (), st.spool->Path ().c_str ());
  st.mosq = nullptr;
  st.spool.reset ();
  st.inflight.clear ();
  st.connected = false;
  if (mosq)
    mosquitto_destroy (mosq);
  return TRUE;
}

/* --------------------------------------------------------------- render */

static GstFlowReturn
gst_mcvmqttsink_render (GstBaseSink * sink, GstBuffer * buffer)
{
  GstMcVolumeMqttSink *self = GST_MCVMQTTSINK (sink);
  State & st = *self->state;
  GstMapInfo map;
  if (!gst_buffer_map (buffer, &map, GST_MAP_READ)) {
    GST_ELEMENT_ERROR (self, RESOURCE, READ, ("cannot map a record buffer"), (NULL));
    return GST_FLOW_ERROR;
  }
  std::string record ((const char *) map.data, map.size);
  gst_buffer_unmap (buffer, &map);
  while (!record.empty () && (record.back () == '\n' || record.back () == '\r'))
    record.pop_back ();
  if (record.empty ())
    return GST_FLOW_OK;

  std::unique_lock < std::mutex > lock (st.lock);
  gint64 seq = 0;
  try {
    seq = st.spool->Append (record);
  } catch (const mcv::plant::SpoolError & e) {
    lock.unlock ();
    GST_ELEMENT_ERROR (self, RESOURCE, WRITE, ("%s", e.what ()), (NULL));
    return GST_FLOW_ERROR;
  }
  if (seq == 0) {
    st.dropped++;
    const guint64 count = st.spool->Count (), bytes = st.spool->Bytes ();
    const guint64 dropped = st.dropped;
    const guint64 max_bytes = st.spool->MaxBytes ();
    const std::string path = st.spool->Path ();
    lock.unlock ();
    GST_ELEMENT_WARNING (self, RESOURCE, NO_SPACE_LEFT,
        ("spool full: record %s dropped (the newest; %" G_GUINT64_FORMAT " dropped so far)",
            mcv::plant::RecordLabel (record).c_str (), dropped),
        ("the spool '%s' holds %" G_GUINT64_FORMAT " records, %" G_GUINT64_FORMAT
            " bytes of spool-max-bytes %" G_GUINT64_FORMAT, path.c_str (), count, bytes,
            max_bytes));
    return GST_FLOW_OK;
  }
  pump_locked (self, st);
  return GST_FLOW_OK;
}

/* ---------------------------------------------------------------- events */

/* End of stream: wait, at most drain-timeout, for the spool to empty while
 * the broker is connected; what is left stays in the spool, said on the
 * bus. */
static void
drain (GstMcVolumeMqttSink * self)
{
  GST_OBJECT_LOCK (self);
  const guint64 timeout = self->settings->drain_timeout;
  GST_OBJECT_UNLOCK (self);
  State & st = *self->state;
  std::unique_lock < std::mutex > lock (st.lock);
  if (!st.spool)
    return;
  const auto deadline = std::chrono::steady_clock::now () +
      std::chrono::nanoseconds (timeout);
  while (st.spool->Count () > 0 && st.connected && !st.flushing)
    if (st.changed.wait_until (lock, deadline) == std::cv_status::timeout)
      break;
  const guint64 left = st.spool->Count ();
  const bool connected = st.connected;
  const std::string path = st.spool->Path (), broker = st.broker;
  lock.unlock ();
  if (left > 0)
    GST_ELEMENT_WARNING (self, RESOURCE, WRITE,
        ("end of stream with %" G_GUINT64_FORMAT " records not delivered; they stay in the "
            "spool '%s' and are delivered first when a pipeline with this spool-location runs "
            "again", left, path.c_str ()),
        ("%s", connected ? ("the broker " + broker +
                " did not acknowledge them within drain-timeout").c_str () :
            ("the broker " + broker + " is not connected").c_str ()));
  else
    GST_INFO_OBJECT (self, "end of stream: every record delivered");
}

static gboolean
gst_mcvmqttsink_event (GstBaseSink * sink, GstEvent * event)
{
  GstMcVolumeMqttSink *self = GST_MCVMQTTSINK (sink);
  if (GST_EVENT_TYPE (event) == GST_EVENT_EOS)
    drain (self);
  return GST_BASE_SINK_CLASS (gst_mcvmqttsink_parent_class)->event (sink, event);
}

static gboolean
gst_mcvmqttsink_unlock (GstBaseSink * sink)
{
  State & st = *GST_MCVMQTTSINK (sink)->state;
  std::lock_guard < std::mutex > lock (st.lock);
  st.flushing = true;
  st.changed.notify_all ();
  return TRUE;
}

static gboolean
gst_mcvmqttsink_unlock_stop (GstBaseSink * sink)
{
  State & st = *GST_MCVMQTTSINK (sink)->state;
  std::lock_guard < std::mutex > lock (st.lock);
  st.flushing = false;
  return TRUE;
}

/* ------------------------------------------------------------ boilerplate */

static void
gst_mcvmqttsink_finalize (GObject * object)
{
  GstMcVolumeMqttSink *self = GST_MCVMQTTSINK (object);
  delete self->state;
  delete self->settings;
  G_OBJECT_CLASS (gst_mcvmqttsink_parent_class)->finalize (object);
}

static void
gst_mcvmqttsink_class_init (GstMcVolumeMqttSinkClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS (klass);
  GstBaseSinkClass *basesink_class = GST_BASE_SINK_CLASS (klass);

  gobject_class->set_property = gst_mcvmqttsink_set_property;
  gobject_class->get_property = gst_mcvmqttsink_get_property;
  gobject_class->finalize = gst_mcvmqttsink_finalize;

  /**
   * GstMcVolumeMqttSink:host:
   *
   * The broker's host name or address. One that cannot be reached (or
   * resolved) when the element starts is no error: the records are spooled
   * and the element keeps trying.
   */
  props ().Add (gobject_class,
      g_param_spec_string ("host", "Host", "The MQTT broker's host name or address",
          DEFAULT_HOST, MCV_PARAM_RW_READY), &Settings::host);
  /**
   * GstMcVolumeMqttSink:port:
   *
   * The broker's TCP port (1883 is MQTT's, 8883 MQTT over TLS's).
   */
  props ().Add (gobject_class,
      g_param_spec_uint ("port", "Port", "The MQTT broker's TCP port", 1, 65535,
          DEFAULT_PORT, MCV_PARAM_RW_READY), &Settings::port);
  /**
   * GstMcVolumeMqttSink:topic:
   *
   * The topic every record is published on (no wildcards). Give each lane
   * its own, e.g. `plant/line1/records`.
   */
  props ().Add (gobject_class,
      g_param_spec_string ("topic", "Topic", "The MQTT topic records are published on",
          DEFAULT_TOPIC, MCV_PARAM_RW_READY), &Settings::topic);
  /**
   * GstMcVolumeMqttSink:qos:
   *
   * MQTT quality of service: 0 (at most once: a record leaves the spool
   * when written to the connection, and one in the connection when it
   * breaks may be lost), 1 (at least once: it leaves the spool when the
   * broker acknowledges it; a repeat carries the same record) or 2 (exactly
   * once between this element and the broker, over one connection).
   */
  props ().Add (gobject_class,
      g_param_spec_uint ("qos", "QoS", "MQTT quality of service: 0, 1 (at least once) or 2",
          0, 2, DEFAULT_QOS, MCV_PARAM_RW_READY), &Settings::qos);
  /**
   * GstMcVolumeMqttSink:client-id:
   *
   * The MQTT client id; unset, libmosquitto makes a random one. Two clients
   * with the same id push each other off the broker: give each lane its own.
   */
  props ().Add (gobject_class,
      g_param_spec_string ("client-id", "Client id", "The MQTT client id (unset: a random one)",
          NULL, MCV_PARAM_RW_READY), &Settings::client_id);
  /**
   * GstMcVolumeMqttSink:username:
   *
   * The user name given to the broker; its password is read from
   * `password-file`.
   */
  props ().Add (gobject_class,
      g_param_spec_string ("username", "Username", "The user name given to the broker",
          NULL, MCV_PARAM_RW_READY), &Settings::username);
  /**
   * GstMcVolumeMqttSink:password-file:
   *
   * A file whose first line is the password of `username` (read when the
   * element starts; the password itself is never a property, so it shows
   * neither in a launch line nor in a pipeline dump). A file that cannot be
   * read fails the state change.
   */
  props ().Add (gobject_class,
      g_param_spec_string ("password-file", "Password file",
          "File whose first line is the password of 'username'", NULL, MCV_PARAM_RW_READY),
      &Settings::password_file);
  /**
   * GstMcVolumeMqttSink:ca-file:
   *
   * PEM file of the certificate authorities the broker's certificate is
   * checked against; set, the connection is TLS.
   */
  props ().Add (gobject_class,
      g_param_spec_string ("ca-file", "CA file",
          "PEM file of the CAs the broker's certificate is checked against (enables TLS)",
          NULL, MCV_PARAM_RW_READY), &Settings::ca_file);
  /**
   * GstMcVolumeMqttSink:cert-file:
   *
   * PEM file of this client's certificate, for brokers that authenticate
   * clients by certificate; needs `key-file` and `ca-file`.
   */
  props ().Add (gobject_class,
      g_param_spec_string ("cert-file", "Certificate file",
          "PEM file of the client's certificate (needs key-file and ca-file)", NULL,
          MCV_PARAM_RW_READY), &Settings::cert_file);
  /**
   * GstMcVolumeMqttSink:key-file:
   *
   * PEM file of the private key of `cert-file` (not encrypted).
   */
  props ().Add (gobject_class,
      g_param_spec_string ("key-file", "Key file",
          "PEM file of the client certificate's private key (not encrypted)", NULL,
          MCV_PARAM_RW_READY), &Settings::key_file);
  /**
   * GstMcVolumeMqttSink:keepalive:
   *
   * Seconds between the client's keep-alive pings; a broker gone silent is
   * noticed after 1.5 times this.
   */
  props ().Add (gobject_class,
      g_param_spec_uint ("keepalive", "Keep-alive", "Seconds between keep-alive pings",
          5, 65535, DEFAULT_KEEPALIVE, MCV_PARAM_RW_READY), &Settings::keepalive);
  /**
   * GstMcVolumeMqttSink:spool-location:
   *
   * The SQLite database of the records not yet acknowledged by the broker,
   * created when it does not exist (its folder must). Unset: the file
   * `gst-mcvolume/mcvmqttsink-TOPIC.sqlite` in the user's cache folder
   * (`$XDG_CACHE_HOME`, `~/.cache`), TOPIC with every character other than
   * letters, digits, `-` and `_` made `_`. One spool belongs to one sink at a
   * time: give each lane its own. A file that cannot be opened or created,
   * or is not a spool, fails the state change.
   */
  props ().Add (gobject_class,
      g_param_spec_string ("spool-location", "Spool location",
          "SQLite file of the records not yet acknowledged (unset: one per topic in the "
          "user's cache folder)", NULL, MCV_PARAM_RW_READY), &Settings::spool_location);
  /**
   * GstMcVolumeMqttSink:spool-max-bytes:
   *
   * The most the spool holds, in bytes of records (SQLite's own pages come
   * on top); 0: no limit. A record that does not fit is dropped (the
   * newest: what is in the spool stays), with a warning naming it.
   */
  props ().Add (gobject_class,
      g_param_spec_uint64 ("spool-max-bytes", "Spool max bytes",
          "Most bytes of records the spool holds (0: no limit); when full the newest record "
          "is dropped", 0, G_MAXUINT64, DEFAULT_SPOOL_MAX_BYTES, MCV_PARAM_RW_READY),
      &Settings::spool_max_bytes);
  /**
   * GstMcVolumeMqttSink:drain-timeout:
   *
   * At the end of the stream, the longest wait (ns) for the spool to empty
   * while the broker is connected; what is left stays in the spool.
   */
  props ().Add (gobject_class,
      g_param_spec_uint64 ("drain-timeout", "Drain timeout",
          "Longest wait at the end of the stream for the spool to be delivered (ns)", 0,
          G_MAXUINT64, DEFAULT_DRAIN_TIMEOUT, MCV_PARAM_RW_READY),
      &Settings::drain_timeout);

  gst_element_class_add_static_pad_template (element_class, &sink_template);
  gst_element_class_set_static_metadata (element_class, "MQTT record sink",
      "Sink/Network",
      "Publishes mcvolume's records to an MQTT broker, spooled in SQLite while it cannot be "
      "reached", "gst-mcvolume developers");

  basesink_class->start = GST_DEBUG_FUNCPTR (gst_mcvmqttsink_start);
  basesink_class->stop = GST_DEBUG_FUNCPTR (gst_mcvmqttsink_stop);
  basesink_class->render = GST_DEBUG_FUNCPTR (gst_mcvmqttsink_render);
  basesink_class->event = GST_DEBUG_FUNCPTR (gst_mcvmqttsink_event);
  basesink_class->unlock = GST_DEBUG_FUNCPTR (gst_mcvmqttsink_unlock);
  basesink_class->unlock_stop = GST_DEBUG_FUNCPTR (gst_mcvmqttsink_unlock_stop);
}

static void
gst_mcvmqttsink_init (GstMcVolumeMqttSink * self)
{
  self->settings = new Settings ();
  self->state = new State ();
}
