// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// How long mcvolume takes to stop a measurement under way (docs/RELIABILITY.md,
// "Stopping a long measurement"). Five mcvscenesrc cameras give one set to an
// mcvolume whose work would take tens of seconds (`points=4294967295`, or
// `method=carving voxels=4294967295`); once it is measuring, the pipeline is
// set to READY, or given a flushing seek, and the time until that returns is
// printed. Each run checks that the measurement was under way and was given up
// (the element's `cancelled` counter), so a figure never comes from a set that
// had already ended.
//
//   build/benches/mcv-bench-stop [RUNS]
//
// It loads the plugins of its own build tree first (a private registry there).

#include <gst/gst.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

namespace {

struct Case {
  const char* name;
  const char* work;  // mcvolume properties that make one set long
  bool flush;        // a flushing seek instead of going to READY
};

guint64 Cancelled(GstElement* mcvolume) {
  GstStructure* stats = nullptr;
  g_object_get(mcvolume, "stats", &stats, nullptr);
  guint64 n = 0;
  if (stats) {
    gst_structure_get_uint64(stats, "cancelled", &n);
    gst_structure_free(stats);
  }
  return n;
}

// Seconds from the request to its return, or < 0 when the run is not valid
// (the reason printed).
double StopOnce(const Case& c) {
  std::string desc = std::string("mcvolume name=m rig=") + MCV_SOURCE_DIR +
                     "/calibration/rig/default-rig.yml " + c.work + " ! fakesink";
  for (int cam = 0; cam < 5; ++cam)
    desc += " mcvscenesrc camera=" + std::to_string(cam) + " output=mask num-buffers=2 ! m.sink_" +
            std::to_string(cam);
  GError* err = nullptr;
  GstElement* pipe = gst_parse_launch(desc.c_str(), &err);
  if (!pipe || err) {
    std::fprintf(stderr, "mcv-bench-stop: %s\n", err ? err->message : "cannot build the pipeline");
    std::exit(1);
  }
  GstElement* m = gst_bin_get_by_name(GST_BIN(pipe), "m");
  gst_element_set_state(pipe, GST_STATE_PLAYING);
  // The five frames are rendered in well under a second; after that the
  // first set is being measured.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const auto t0 = std::chrono::steady_clock::now();
  if (c.flush) {
    if (!gst_element_seek_simple(pipe, GST_FORMAT_TIME,
                                 static_cast<GstSeekFlags>(GST_SEEK_FLAG_FLUSH), 0))
      std::fprintf(stderr, "%s: the seek was refused\n", c.name);
  } else {
    gst_element_set_state(pipe, GST_STATE_READY);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const guint64 cancelled = Cancelled(m);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(m);
  gst_object_unref(pipe);
  if (cancelled == 0) {
    std::fprintf(stderr, "%s: no measurement was under way (cancelled 0); run not counted\n",
                 c.name);
    return -1;
  }
  return seconds;
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 10;
  g_setenv("GST_PLUGIN_PATH_1_0", MCV_BUILD_DIR "/plugins", FALSE);
  g_setenv("GST_REGISTRY_1_0", MCV_BUILD_DIR "/benches/stop-bench-registry.bin", FALSE);
  gst_init(&argc, &argv);

  const Case cases[] = {
      {"points, READY", "points=4294967295", false},
      {"points, flushing seek", "points=4294967295", true},
      {"carving, READY", "method=carving voxels=4294967295", false},
  };
  std::printf("%-22s %5s %10s %10s %10s\n", "case", "runs", "min ms", "median ms", "max ms");
  int status = 0;
  for (const Case& c : cases) {
    std::vector<double> ms;
    for (int i = 0; i < runs; ++i) {
      const double s = StopOnce(c);
      if (s >= 0) ms.push_back(s * 1000.0);
    }
    if (ms.empty()) {
      status = 1;
      continue;
    }
    std::sort(ms.begin(), ms.end());
    std::printf("%-22s %5zu %10.1f %10.1f %10.1f\n", c.name, ms.size(), ms.front(),
                ms[ms.size() / 2], ms.back());
  }
  return status;
}
