// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// Golden records: whole pipelines (gst_parse_launch ... ! appsink), every
// one seeded and so deterministic, whose output is compared byte for byte
// with records stored in tests/golden/records/. They hold the output fixed
// while code moves: a change that alters a single digit of any record fails
// here, naming the case, the file, the line and both lines.
//
// Per case, up to four files in tests/golden/records/:
//   <case>.jsonl   the exact bytes mcvolume pushed on its src pad (JSON lines)
//   <case>.bus     every element message mcvolume posted, as
//                  gst_structure_to_string, then its `stats` property at the end
//   <case>.meta    the GstMcVolumeMeta of every output buffer, each field
//                  printed with 17 significant digits (round-trip exact)
//   <case>.frames  the annotated operator view instead of JSON: caps, then the
//                  SHA-256 of every frame's pixels
//
// The records' capture time (`utc`, and the `id` made of it) is the wall
// clock's: each run checks that every record's utc is its running time after
// one instant within the run (the clock's relation to the real time, taken at
// the first set), then writes every utc as 1970-01-01T00:00:00.000000Z before
// comparing (Normalise).
//
// Regenerating (only after a change that is meant to alter the output, and
// say why in the commit):
//   MCV_GOLDEN_UPDATE=1 meson test -C build --suite golden
// rewrites the files under $MCV_SOURCE_ROOT/tests/golden/records/.
//
// Cases on the development images (MCV_DEV_DATA, set by tests/meson.build)
// are skipped when the data is not there.
//
// CPU dispatch: the measurement kernel (AVX-512, AVX2 or scalar; popcnt),
// the Sobol' sampler (AVX-512 with GFNI, AVX2, scalar), the pseudo-random
// generator's twist (AVX-512DQ, AVX2, scalar) and the grey-threshold blur
// (AVX2 or SSE2) choose their code at run time, as do OpenCV, glibc's libm
// (FMA variants) and GStreamer's orc. The records are the same bits on
// every path, so they are compared as they come on any CPU, with no
// tolerance. Checked on 12-18 with the records of this commit: natively
// (AVX-512), and under Debian's qemu-user, whose CPU models change what
// every one of those dispatchers sees:
//   qemu-x86_64 -cpu max      AVX2 and FMA, no AVX-512    every case
//   qemu-x86_64 -cpu Nehalem  SSE4.2 and popcnt, no AVX   every case
//   qemu-x86_64 -cpu qemu64   SSE2 only, no popcnt        every case
// (`meson test -C build --suite golden --wrapper 'qemu-x86_64 -cpu Nehalem'
// -t 20` repeats it: 5 to 30 minutes a model). Without qemu, and in
// minutes, `MCV_CPU_PATH=scalar` (or `avx2`) before `meson test` holds
// mcvolume's own dispatchers (lib/core/cpu.h: kernel, sampler, twist, blur)
// to that path; OpenCV, libm and orc still follow the CPU.
// Nor do the records depend on the thread count (the kernel splits
// replicates between threads, never their points): the same files under
// `taskset -c 0`, and with std::thread::hardware_concurrency() made 7 by an
// LD_PRELOAD of get_nprocs.
#include <gst/app/gstappsink.h>
#include <gst/gst.h>
#include <gst/video/video.h>
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <gst/mcvolume/gstmcvolumemeta.h>

#include <cinttypes>
#include <regex>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

std::string Env(const char* name) {
  const char* v = g_getenv(name);
  return v ? v : "";
}

std::string Rig() { return Env("MCV_SOURCE_ROOT") + "/calibration/rig/default-rig.yml"; }

std::string DevData() { return Env("MCV_DEV_DATA"); }

bool HaveDevData() {
  const std::string dev = DevData();
  return !dev.empty() && g_file_test((dev + "/gt_cameras.yml").c_str(), G_FILE_TEST_EXISTS);
}

const char* const kCameraNames[5] = {"top", "east", "north", "west", "south"};

// The development rig's true cameras (gt_cameras.yml or gt_cameras_seq.yml:
// camN maps with R and t) as a rig file (camera_N maps), written with
// OpenCV alone so the test does not lean on the project's own reader.
std::string DevRigFile(const std::string& name) {
  cv::FileStorage in(DevData() + "/" + name, cv::FileStorage::READ);
  const std::string path = std::string(g_get_tmp_dir()) + "/mcv-golden-" +
                           std::to_string(getpid()) + "-" + name;
  cv::FileStorage out(path, cv::FileStorage::WRITE);
  for (int i = 0;; ++i) {
    const cv::FileNode n = in["cam" + std::to_string(i)];
    if (n.empty()) break;
    cv::Mat K, d, R, t;
    n["camera_matrix"] >> K;
    n["distortion_coefficients"] >> d;
    n["R"] >> R;
    n["t"] >> t;
    out << ("camera_" + std::to_string(i)) << "{";
    out << "image_width" << static_cast<int>(n["image_width"]);
    out << "image_height" << static_cast<int>(n["image_height"]);
    out << "camera_matrix" << K << "distortion_coefficients" << d;
    out << "rotation_matrix" << R << "translation_vector" << t.reshape(1, 3);
    out << "}";
  }
  return path;
}

std::string Fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string MetaLine(GstBuffer* buf) {
  const GstMcVolumeMeta* m = gst_buffer_get_mcvolume_meta(buf);
  if (!m) return "none";
  std::string s = "volume=" + Fmt(m->volume) + " stderr=" + Fmt(m->stderr_) +
                  " raw-volume=" + Fmt(m->raw_volume) + " adjustment=" + Fmt(m->adjustment) +
                  " points=" + std::to_string(m->points) + " hits=" + std::to_string(m->hits) +
                  " box=";
  for (int i = 0; i < 6; ++i) s += (i ? "," : "") + Fmt(m->box[i]);
  s += " box-volume=" + Fmt(m->box_volume) + " views=" + std::to_string(m->views) +
       " complete=" + std::to_string(m->complete ? 1 : 0) +
       " object-id=" + std::to_string(m->object_id) + " pts=" + std::to_string(m->pts) +
       " running-time=" + std::to_string(m->running_time) + " mass=" + Fmt(m->mass) +
       " shared-views=" + std::to_string(m->shared_views);
  return s;
}

struct Output {
  std::string jsonl, bus, meta, frames;
};

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

// What a JSON line holds for `key` (a string's text, or a number's), or "".
std::string JsonValue(const std::string& line, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const size_t p = line.find(k);
  if (p == std::string::npos) return "";
  size_t start = p + k.size(), end;
  if (line[start] == '"') end = line.find('"', ++start);
  else end = line.find_first_of(",}", start);
  return end == std::string::npos ? "" : line.substr(start, end - start);
}

// Microseconds since the Unix epoch of "YYYY-MM-DDTHH:MM:SS.ffffffZ", or -1.
int64_t ParseUtc(const std::string& utc) {
  int y, mo, d, h, mi, sec, us;
  if (utc.size() != 27 || std::sscanf(utc.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d.%6dZ", &y, &mo, &d, &h,
                                      &mi, &sec, &us) != 7)
    return -1;
  GDateTime* t = g_date_time_new_utc(y, mo, d, h, mi, sec);
  if (!t) return -1;
  const int64_t out = g_date_time_to_unix(t) * 1000000 + us;
  g_date_time_unref(t);
  return out;
}

// Checks that every record of the run has a utc `running-time` after one
// instant between `start_us` and `end_us` (the wall clock around the run),
// and an id of its lane, utc and set; then writes every utc in the outputs
// as the Unix epoch, so that they compare from run to run.
void Normalise(Output* out, int64_t start_us, int64_t end_us) {
  int64_t offset = -1;
  for (const std::string& line : Lines(out->jsonl)) {
    const std::string utc = JsonValue(line, "utc"), rt = JsonValue(line, "running-time");
    const int64_t us = ParseUtc(utc);
    ASSERT_GE(us, 0) << "utc is not ISO 8601 with microseconds: " << line;
    ASSERT_NE(rt, "null") << line;
    const int64_t at = us - std::stoll(rt) / 1000;
    if (offset < 0) offset = at;
    EXPECT_LE(std::llabs(at - offset), 2)
        << "utc is not its running time after the same instant: " << line;
    EXPECT_GE(at, start_us - 2) << line;
    EXPECT_LE(at, end_us + 2) << line;
    EXPECT_EQ(
        JsonValue(line, "id")
            .rfind(JsonValue(line, "lane") + "/" + utc + "/" + JsonValue(line, "set") + "/", 0),
        0u)
        << line;
  }
  static const std::regex utc("[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}\\.[0-9]{6}Z");
  for (std::string* text : {&out->jsonl, &out->bus, &out->meta})
    *text = std::regex_replace(*text, utc, "1970-01-01T00:00:00.000000Z");
}

// Runs the pipeline to its end: what the appsink named "out" received, and
// what the element named "m" posted.
Output RunPipeline(const std::string& desc, bool video) {
  const int64_t start_us = g_get_real_time();
  Output out;
  GError* err = nullptr;
  GstElement* pipe = gst_parse_launch(desc.c_str(), &err);
  EXPECT_EQ(err, nullptr) << (err ? err->message : "") << "\n" << desc;
  if (err) g_error_free(err);
  if (!pipe) return out;
  GstElement* sink = gst_bin_get_by_name(GST_BIN(pipe), "out");
  GstElement* m = gst_bin_get_by_name(GST_BIN(pipe), "m");
  EXPECT_NE(sink, nullptr);
  EXPECT_NE(m, nullptr);
  EXPECT_NE(gst_element_set_state(pipe, GST_STATE_PLAYING), GST_STATE_CHANGE_FAILURE) << desc;
  bool caps_written = false;
  for (;;) {
    // Until end of stream (a hang is the test's timeout).
    GstSample* sample = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), 600 * GST_SECOND);
    if (!sample) break;
    GstBuffer* buf = gst_sample_get_buffer(sample);
    if (video) {
      if (!caps_written) {
        gchar* caps = gst_caps_to_string(gst_sample_get_caps(sample));
        out.frames += std::string("caps: ") + caps + "\n";
        g_free(caps);
        caps_written = true;
      }
      GstVideoInfo info;
      gst_video_info_from_caps(&info, gst_sample_get_caps(sample));
      GstVideoFrame frame;
      if (gst_video_frame_map(&frame, &info, buf, GST_MAP_READ)) {
        // The pixels row by row, without the rows' padding.
        GChecksum* sum = g_checksum_new(G_CHECKSUM_SHA256);
        const int row_bytes = GST_VIDEO_FRAME_COMP_PSTRIDE(&frame, 0) *
                              GST_VIDEO_FRAME_WIDTH(&frame);
        for (int r = 0; r < GST_VIDEO_FRAME_HEIGHT(&frame); ++r)
          g_checksum_update(sum,
                            static_cast<const guchar*>(GST_VIDEO_FRAME_PLANE_DATA(&frame, 0)) +
                                r * GST_VIDEO_FRAME_PLANE_STRIDE(&frame, 0),
                            row_bytes);
        out.frames += std::to_string(GST_BUFFER_PTS(buf)) + " " + g_checksum_get_string(sum) + "\n";
        g_checksum_free(sum);
        gst_video_frame_unmap(&frame);
      } else {
        ADD_FAILURE() << "cannot map an annotated frame";
      }
    } else {
      GstMapInfo map;
      if (gst_buffer_map(buf, &map, GST_MAP_READ)) {
        out.jsonl.append(reinterpret_cast<const char*>(map.data), map.size);
        gst_buffer_unmap(buf, &map);
      }
      out.meta += MetaLine(buf) + "\n";
    }
    gst_sample_unref(sample);
  }
  EXPECT_TRUE(gst_app_sink_is_eos(GST_APP_SINK(sink))) << "the stream did not end: " << desc;
  // The element's messages, up to the pipeline's end of stream.
  GstBus* bus = gst_element_get_bus(pipe);
  for (;;) {
    GstMessage* msg = gst_bus_timed_pop_filtered(
        bus, 60 * GST_SECOND,
        static_cast<GstMessageType>(GST_MESSAGE_ELEMENT | GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
    if (!msg) {
      ADD_FAILURE() << "no end-of-stream message: " << desc;
      break;
    }
    const GstMessageType type = GST_MESSAGE_TYPE(msg);
    if (type == GST_MESSAGE_ERROR) {
      GError* e = nullptr;
      gchar* dbg = nullptr;
      gst_message_parse_error(msg, &e, &dbg);
      ADD_FAILURE() << "error: " << e->message << " | " << (dbg ? dbg : "") << "\n" << desc;
      g_error_free(e);
      g_free(dbg);
    } else if (type == GST_MESSAGE_ELEMENT && GST_MESSAGE_SRC(msg) == GST_OBJECT(m)) {
      gchar* text = gst_structure_to_string(gst_message_get_structure(msg));
      out.bus += std::string(text) + "\n";
      g_free(text);
    }
    gst_message_unref(msg);
    if (type != GST_MESSAGE_ELEMENT) break;
  }
  gst_object_unref(bus);
  GstStructure* stats = nullptr;
  g_object_get(m, "stats", &stats, nullptr);
  gchar* text = stats ? gst_structure_to_string(stats) : nullptr;
  out.bus += std::string("stats: ") + (text ? text : "none") + "\n";
  g_free(text);
  if (stats) gst_structure_free(stats);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(m);
  gst_object_unref(sink);
  gst_object_unref(pipe);
  Normalise(&out, start_us, g_get_real_time());
  return out;
}

std::string RecordPath(const std::string& name) {
  return Env("MCV_SOURCE_ROOT") + "/tests/golden/records/" + name;
}

// Compares `got` with the stored file byte for byte (or rewrites the file
// under MCV_GOLDEN_UPDATE=1); on a difference, names the first line that
// differs and shows both.
void Check(const std::string& name, const std::string& got) {
  const std::string path = RecordPath(name);
  if (Env("MCV_GOLDEN_UPDATE") == "1") {
    std::ofstream(path, std::ios::binary) << got;
    std::printf("wrote %s (%zu bytes)\n", path.c_str(), got.size());
    return;
  }
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in.good()) << path << " is missing: run with MCV_GOLDEN_UPDATE=1 to write it";
  std::stringstream text;
  text << in.rdbuf();
  const std::string want = text.str();
  if (want == got) return;
  const std::vector<std::string> a = Lines(want), b = Lines(got);
  for (size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    const std::string wa = i < a.size() ? a[i] : "(no line)";
    const std::string gb = i < b.size() ? b[i] : "(no line)";
    if (wa != gb) {
      ADD_FAILURE() << name << " line " << i + 1 << " differs\n  stored: " << wa
                    << "\n  now:    " << gb;
      return;
    }
  }
  ADD_FAILURE() << name << " differs from the stored file (line endings or the final newline)";
}

void CheckAll(const std::string& name, const Output& out, bool video = false) {
  if (video) {
    Check(name + ".frames", out.frames);
  } else {
    Check(name + ".jsonl", out.jsonl);
    Check(name + ".meta", out.meta);
  }
  Check(name + ".bus", out.bus);
}

// mcvolume (named m, output to the appsink named out) with `props`, and one
// branch per camera, `branch(cam)` ending where m.sink_<cam> is linked.
template <typename Branch>
std::string Pipeline(const std::string& props, const Branch& branch, int cameras = 5,
                     const std::string& out_caps = "") {
  std::string desc = "mcvolume name=m " + props + " ! " + out_caps + "appsink name=out sync=false";
  for (int cam = 0; cam < cameras; ++cam)
    desc += " " + branch(cam) + " ! m.sink_" + std::to_string(cam);
  return desc;
}

// The paper's ball as the README renders it, segmented by silhouettesegment.
std::string DemoBranch(int cam, int frames = 1) {
  return "mcvscenesrc camera=" + std::to_string(cam) + " num-buffers=" + std::to_string(frames) +
         " ! silhouettesegment";
}

// Three balls on a moving belt, exact masks (as the fault tests' belt).
std::string BeltBranch(int cam) {
  return "mcvscenesrc camera=" + std::to_string(cam) +
         " output=mask belt-speed=720 count=3 spacing=200 radius=30 "
         "position=\"<-70.0,-50.0,30.0>\" num-buffers=24";
}

class Golden : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { gst_init(nullptr, nullptr); }
};

// The README's main command: the record the README prints.
TEST_F(Golden, ReadmeDemo) {
  const Output out = RunPipeline(Pipeline("rig=" + Rig(), [](int c) { return DemoBranch(c); }),
                                 false);
  // The README's figure, checked on its own as well.
  EXPECT_NE(out.jsonl.find("\"volume\":215.91547837264835,"), std::string::npos) << out.jsonl;
  CheckAll("demo", out);
}

// The README's second command: the paper's pseudo-random points and box.
TEST_F(Golden, ReadmeRandomPaperBox) {
  const Output out = RunPipeline(Pipeline("rig=" + Rig() + " sampler=random bounds=paper",
                                          [](int c) { return DemoBranch(c, 4); }),
                                 false);
  CheckAll("random-paper", out);
}

TEST_F(Golden, Carving) {
  CheckAll("carving", RunPipeline(Pipeline("rig=" + Rig() + " method=carving",
                                           [](int c) { return DemoBranch(c); }),
                                  false));
}

// Stratified, with a seed, an adjustment and a density (mass).
TEST_F(Golden, Stratified) {
  CheckAll("stratified",
           RunPipeline(
               Pipeline("rig=" + Rig() + " method=stratified seed=7 adjustment=0.95 density=1.05",
                        [](int c) { return DemoBranch(c); }),
               false));
}

// Points drawn until the relative error is reached.
TEST_F(Golden, TargetRelativeError) {
  CheckAll("target-rel-error", RunPipeline(Pipeline("rig=" + Rig() + " target-rel-error=0.0004",
                                                    [](int c) { return DemoBranch(c); }),
                                           false));
}

// Enough points that the kernel splits the replicates between threads
// (kParallelPoints), pseudo-random ones.
TEST_F(Golden, ManyPointsOnThreads) {
  CheckAll("many-points",
           RunPipeline(Pipeline("rig=" + Rig() + " sampler=random points=600000 seed=11",
                                [](int c) { return DemoBranch(c); }),
                       false));
}

// trigger=per-object: three balls pass, one record each.
TEST_F(Golden, PerObjectBelt) {
  CheckAll(
      "per-object-belt",
      RunPipeline(Pipeline("rig=" + Rig() + " trigger=per-object points=5000", BeltBranch), false));
}

// Two balls in every view at once, every-set: one record per object per set.
TEST_F(Golden, SeveralObjectsInOneSet) {
  CheckAll("several-objects",
           RunPipeline(Pipeline("rig=" + Rig(),
                                [](int c) {
                                  return "mcvscenesrc camera=" + std::to_string(c) +
                                         " count=2 spacing=110 radius=30 "
                                         "position=\"<135.0,-50.0,30.0>\" num-buffers=2 ! "
                                         "silhouettesegment";
                                }),
                       false));
}

// A turned superquadric as exact masks, the paper's box and random points.
TEST_F(Golden, SuperquadricMasks) {
  CheckAll("superquadric",
           RunPipeline(Pipeline("rig=" + Rig() + " sampler=random bounds=paper seed=3",
                                [](int c) {
                                  return "mcvscenesrc camera=" + std::to_string(c) +
                                         " shape=superquadric semi-axes=\"<40.0,28.0,22.0>\" "
                                         "exponents=\"<0.5,0.8>\" orientation=\"<30.0,0.0,0.0>\" "
                                         "output=mask num-buffers=1";
                                }),
                       false));
}

// Two meshes (a file) on a moving belt, exact masks.
std::string MeshBeltBranch(int cam) {
  return "mcvscenesrc camera=" + std::to_string(cam) +
         " shape=mesh mesh=" + Env("MCV_SOURCE_ROOT") +
         "/tests/fuzz/corpus/mesh/dumbbell.obj orientation=\"<20.0,0.0,0.0>\" output=mask "
         "belt-speed=600 count=2 spacing=150 position=\"<20.0,-50.0,6.5>\" num-buffers=20";
}

// A mesh file on a moving belt, per-object, with combine=mean.
TEST_F(Golden, MeshBelt) {
  CheckAll("mesh-belt",
           RunPipeline(Pipeline("rig=" + Rig() + " trigger=per-object combine=mean points=20000",
                                MeshBeltBranch),
                       false));
}

// The annotated operator view of the same belt instead of JSON.
TEST_F(Golden, OperatorView) {
  CheckAll("operator-view",
           RunPipeline(Pipeline("rig=" + Rig() + " trigger=per-object combine=mean points=20000",
                                MeshBeltBranch, 5, "video/x-raw,format=BGRx ! "),
                       true),
           true);
}

// The development images: one still scene per object, through the real
// segmentation against each camera's empty belt, with the true cameras.
std::string DevStaticBranch(const std::string& scene, int cam, const std::string& segment) {
  const std::string dev = DevData(), name = std::to_string(cam) + "_" + kCameraNames[cam];
  return "filesrc location=" + dev + "/static/" + scene + "/rgb_cam" + name +
         ".png ! pngdec ! videoconvert ! silhouettesegment background=" + dev + "/background/cam" +
         name + ".png " + segment + " ! imagefreeze num-buffers=1";
}

void DevStatic(const std::string& golden, const std::string& scene, const std::string& measure,
               const std::string& segment) {
  const std::string rig = DevRigFile("gt_cameras.yml");
  CheckAll(golden, RunPipeline(Pipeline("rig=" + rig + " " + measure,
                                        [&](int c) { return DevStaticBranch(scene, c, segment); }),
                               false));
  std::remove(rig.c_str());
}

TEST_F(Golden, DevBall) {
  if (!HaveDevData()) GTEST_SKIP() << "no development data (MCV_DEV_DATA=" << DevData() << ")";
  DevStatic("dev-ball", "s01_ball_a", "", "");
}

TEST_F(Golden, DevEgg) {
  if (!HaveDevData()) GTEST_SKIP() << "no development data (MCV_DEV_DATA=" << DevData() << ")";
  DevStatic("dev-egg", "s04_egg_a", "", "");
}

// Soft masks: the anti-aliased outline's coverage, located to 1/4 px.
TEST_F(Golden, DevEggSoftSubpixel) {
  if (!HaveDevData()) GTEST_SKIP() << "no development data (MCV_DEV_DATA=" << DevData() << ")";
  DevStatic("dev-egg-soft", "s04_egg_a", "soft-masks=true subpixel=4", "soft-edges=true");
}

// The development belt sequence (three objects, JPEG frames) per object,
// segmented against the empty belt.
TEST_F(Golden, DevSequencePerObject) {
  if (!HaveDevData()) GTEST_SKIP() << "no development data (MCV_DEV_DATA=" << DevData() << ")";
  const std::string rig = DevRigFile("gt_cameras_seq.yml"), dev = DevData();
  CheckAll("dev-sequence",
           RunPipeline(Pipeline("rig=" + rig + " trigger=per-object points=20000",
                                [&](int c) {
                                  const std::string name = std::to_string(c) + "_" +
                                                           kCameraNames[c];
                                  return "multifilesrc location=" + dev +
                                         "/seq/d1_ball_egg_egg/cam" + name +
                                         "/frame_%03d.jpg caps=image/jpeg,framerate=30/1 ! "
                                         "jpegdec ! videoconvert ! silhouettesegment background=" +
                                         dev + "/background_seq/cam" + name + ".jpg ! queue";
                                }),
                       false));
  std::remove(rig.c_str());
}

}  // namespace
