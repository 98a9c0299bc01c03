// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Recording and replay, as a user runs them: pipelines/record.sh records a
// live synthetic run (five mcvscenesrc, fixed seed) to a Matroska file,
// pipelines/replay.sh measures the file again, and the replayed records must
// be the recorded ones. Also: the file's tracks, and a recording ended by
// Ctrl-C (SIGINT) that must still be a complete file with its records.
#include <gst/gst.h>
#include <gst/pbutils/pbutils.h>
#include <glib.h>
#include <glib/gstdio.h>
#include <gtest/gtest.h>

#include "run_command.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

using mcv::test::Env;
using mcv::test::RunCommand;

std::string Script(const char* name) { return Env("MCV_SOURCE_ROOT") + "/pipelines/" + name; }
std::string Rig() { return Env("MCV_SOURCE_ROOT") + "/calibration/rig/default-rig.yml"; }

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

long long Integer(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const size_t at = json.find(k);
  if (at == std::string::npos) return -1;
  return std::strtoll(json.c_str() + at + k.size(), nullptr, 10);
}

// The record without its running time (see RunningTimeIsShiftedByTheFileStart)
// and without the fields that are the replay's own: the wall-clock time
// `utc` and the `id` made from it.
std::string WithoutRunningTime(const std::string& json) {
  return std::regex_replace(
      json, std::regex("\"(running-time\":[0-9]+|utc\":\"[^\"]*\"|id\":\"[^\"]*\"),?"), "");
}

class Recording : public ::testing::Test {
 protected:
  // Shared by the tests: one recording and its replay.
  static void SetUpTestSuite() {
    gchar* dir = g_dir_make_tmp("mcv-recording-XXXXXX", nullptr);
    dir_ = dir;
    g_free(dir);
    file_ = dir_ + "/run.mkv";
    int status = 0;
    std::string err;
    live_ = RunCommand(
        {"bash", Script("record.sh"), "--synthetic", "--format", "GRAY8", "--frames", "8", "--seed",
         "7", "--points", "20000", "--latency", Latency(), "--measure", Measure(), file_},
        &status, &err);
    record_status_ = status;
    record_err_ = err;
    replayed_ = RunCommand({"bash", Script("replay.sh"), "--seed", "7", "--points", "20000",
                            "--measure", Measure(), file_, Rig()},
                           &status, &err);
    replay_status_ = status;
    replay_err_ = err;
  }
  static void TearDownTestSuite() {
    g_remove(file_.c_str());
    g_rmdir(dir_.c_str());
  }
  // Five free-running cameras have arbitrary phases: a set may span up to a
  // frame (99 ms at 10 fps), and only complete sets are measured, so the
  // live run and the replay agree on which sets exist.
  static std::string Measure() { return "sync-tolerance=99000000 min-views=5"; }
  // A set measured live without a view that came too late cannot be
  // replayed (the replay waits for every view); on a loaded test machine a
  // segmentation branch can lag by most of a second, so wait long.
  static std::string Latency() { return "3000000000"; }

  static std::string dir_, file_, live_, replayed_, record_err_, replay_err_;
  static int record_status_, replay_status_;
};
std::string Recording::dir_, Recording::file_, Recording::live_, Recording::replayed_,
    Recording::record_err_, Recording::replay_err_;
int Recording::record_status_ = -1, Recording::replay_status_ = -1;

TEST_F(Recording, ScriptsPrintTheirLaunchLines) {
  ASSERT_EQ(record_status_, 0) << record_err_;
  ASSERT_EQ(replay_status_, 0) << replay_err_;
  EXPECT_NE(record_err_.find("gst-launch-1.0 -q -e "), std::string::npos) << record_err_;
  EXPECT_NE(record_err_.find("matroskamux"), std::string::npos) << record_err_;
  EXPECT_NE(replay_err_.find("matroskademux"), std::string::npos) << replay_err_;
}

TEST_F(Recording, ReplayGivesTheRecordedMeasurements) {
  ASSERT_EQ(record_status_, 0) << record_err_;
  ASSERT_EQ(replay_status_, 0) << replay_err_;
  const std::vector<std::string> live = Lines(live_), replayed = Lines(replayed_);
  // The five live sources share one frame grid (each starts at the next
  // multiple of 100 ms after it is started), so no set is lost after the
  // first: consecutive frame times, and at most the first and last of the
  // eight frames unmatched (a camera that started one frame later).
  ASSERT_GE(live.size(), 7u) << live_ << record_err_;
  for (size_t i = 1; i < live.size(); ++i)
    EXPECT_EQ(Integer(live[i], "pts") - Integer(live[i - 1], "pts"), 100000000) << live_;
  ASSERT_EQ(replayed.size(), live.size()) << "live:\n" << live_ << "replayed:\n" << replayed_;
  for (size_t i = 0; i < live.size(); ++i) {
    EXPECT_NE(live[i].find("\"complete\":true"), std::string::npos) << live[i];
    // Same frames, same masks, same seed for set i: the same points, so the
    // same hits, volume, standard error, box and pts, digit for digit.
    EXPECT_EQ(WithoutRunningTime(replayed[i]), WithoutRunningTime(live[i]));
  }
}

TEST_F(Recording, RunningTimeIsShiftedByTheFileStart) {
  ASSERT_EQ(record_status_, 0) << record_err_;
  ASSERT_EQ(replay_status_, 0) << replay_err_;
  const std::vector<std::string> live = Lines(live_), replayed = Lines(replayed_);
  ASSERT_EQ(replayed.size(), live.size());
  ASSERT_GE(live.size(), 1u);
  // matroskademux starts its segment at the file's first timestamp, so every
  // running time of the replay is the live one minus that one constant
  // (the pts are the recorded ones, to the nanosecond).
  const long long shift = Integer(live[0], "running-time") - Integer(replayed[0], "running-time");
  EXPECT_GE(shift, 0);
  EXPECT_LE(shift, Integer(live[0], "pts"));
  for (size_t i = 0; i < live.size(); ++i) {
    EXPECT_EQ(Integer(live[i], "pts"), Integer(replayed[i], "pts"));
    EXPECT_EQ(Integer(live[i], "running-time") - Integer(replayed[i], "running-time"), shift);
  }
}

TEST_F(Recording, FileHoldsTheRecordsMadeLive) {
  ASSERT_EQ(record_status_, 0) << record_err_;
  int status = 0;
  std::string err;
  const std::string stored = RunCommand({"bash", Script("replay.sh"), "--recorded", file_}, &status,
                                        &err);
  ASSERT_EQ(status, 0) << err;
  ASSERT_GE(Lines(live_).size(), 2u) << record_err_;
  EXPECT_EQ(stored, live_) << "the text track holds exactly the JSON lines printed live";
}

// The file describes itself: the settings it was measured with are tags,
// the rig is attached, and a replay with other settings says so.
TEST_F(Recording, FileHoldsItsSettingsAndRig) {
  ASSERT_EQ(record_status_, 0) << record_err_;
  int status = 0;
  std::string err;
  const std::string settings = RunCommand({"bash", Script("replay.sh"), "--settings", file_},
                                          &status, &err);
  ASSERT_EQ(status, 0) << err;
  for (const char* line : {"CAMERAS=5", "SEED=7", "POINTS=20000", "RIG=default-rig.yml"})
    EXPECT_NE(settings.find(std::string(line) + "\n"), std::string::npos) << line << "\n"
                                                                          << settings;
  EXPECT_NE(settings.find("SOFTWARE=" + Env("MCV_VERSION") + "\n"), std::string::npos) << settings;
  // Measured again with another seed: the replay runs, and says that its
  // records will not be the recording's.
  const std::string other = RunCommand(
      {"bash", Script("replay.sh"), "--seed", "3", "--cameras", "5", file_}, &status, &err);
  ASSERT_EQ(status, 0) << err;
  EXPECT_NE(err.find("replay: --seed \"3\" differs from the recorded \"7\""), std::string::npos)
      << err;
  EXPECT_EQ(err.find("--cameras"), std::string::npos) << "the same value is no difference: " << err;
  EXPECT_EQ(Lines(other).size(), Lines(live_).size());
  EXPECT_NE(other, replayed_);
}

TEST_F(Recording, FileHoldsFiveCamerasAndOneTextTrack) {
  ASSERT_EQ(record_status_, 0) << record_err_;
  GError* error = nullptr;
  GstDiscoverer* discoverer = gst_discoverer_new(30 * GST_SECOND, &error);
  ASSERT_NE(discoverer, nullptr) << (error ? error->message : "");
  gchar* uri = gst_filename_to_uri(file_.c_str(), nullptr);
  GstDiscovererInfo* info = gst_discoverer_discover_uri(discoverer, uri, &error);
  g_free(uri);
  ASSERT_NE(info, nullptr) << (error ? error->message : "");
  EXPECT_EQ(gst_discoverer_info_get_result(info), GST_DISCOVERER_OK);
  GList* video = gst_discoverer_info_get_video_streams(info);
  GList* text = gst_discoverer_info_get_subtitle_streams(info);
  EXPECT_EQ(g_list_length(video), 5u);
  EXPECT_EQ(g_list_length(text), 1u);
  int n = 0;
  for (GList* l = video; l; l = l->next, ++n) {
    GstDiscovererVideoInfo* v = GST_DISCOVERER_VIDEO_INFO(l->data);
    EXPECT_EQ(gst_discoverer_video_info_get_width(v), 1280u);
    EXPECT_EQ(gst_discoverer_video_info_get_height(v), 720u);
    GstCaps* caps = gst_discoverer_stream_info_get_caps(GST_DISCOVERER_STREAM_INFO(v));
    gchar* s = gst_caps_to_string(caps);
    EXPECT_NE(std::string(s).find("video/x-raw"), std::string::npos) << s;
    EXPECT_NE(std::string(s).find("GRAY8"), std::string::npos) << s;
    g_free(s);
    gst_caps_unref(caps);
    // Tracks are in camera order and named after their camera.
    const GstTagList* tags = gst_discoverer_stream_info_get_tags(GST_DISCOVERER_STREAM_INFO(v));
    gchar* title = nullptr;
    ASSERT_TRUE(tags && gst_tag_list_get_string(tags, GST_TAG_TITLE, &title)) << "track " << n;
    EXPECT_EQ(std::string(title), "camera_" + std::to_string(n));
    g_free(title);
  }
  // Eight frames at 10 fps: about 0.8 s in the file, time-aligned.
  const GstClockTime duration = gst_discoverer_info_get_duration(info);
  EXPECT_GT(duration, 400 * GST_MSECOND);
  EXPECT_LT(duration, 2 * GST_SECOND);
  gst_discoverer_stream_info_list_free(video);
  gst_discoverer_stream_info_list_free(text);
  gst_discoverer_info_unref(info);
  g_object_unref(discoverer);
}

// A recording without a frame limit, ended by SIGINT as Ctrl-C ends it.
// trigger=per-object into the file: two objects stand in view for the whole
// run, so every set but none of the records is written until the stream
// ends; the record track is kept going by mcvolume's gap buffers
// (record.sh sets gap-buffers=true), so matroskamux waits for it and the
// two records made at end of stream are in the file. The replay with the
// same trigger gives them again, digit for digit.
TEST(RecordingPerObject, RecordsAreStoredAndReplayed) {
  gchar* dir = g_dir_make_tmp("mcv-recording-XXXXXX", nullptr);
  const std::string file = std::string(dir) + "/per-object.mkv";
  const std::string measure = "trigger=per-object sync-tolerance=99000000 min-views=5";
  int status = 0;
  std::string err;
  const std::string live = RunCommand(
      {"bash", Script("record.sh"), "--synthetic", "--format", "GRAY8", "--frames", "8", "--seed",
       "7", "--points", "20000", "--latency", "3000000000", "--scene", "count=2 spacing=160",
       "--measure", measure, file},
      &status, &err);
  ASSERT_EQ(status, 0) << err;
  const std::vector<std::string> a = Lines(live);
  ASSERT_EQ(a.size(), 2u) << live << err;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(Integer(a[i], "object-id"), static_cast<long long>(i)) << a[i];
    EXPECT_NE(a[i].find("\"sets\":["), std::string::npos) << a[i];
  }
  const std::string stored = RunCommand({"bash", Script("replay.sh"), "--recorded", file}, &status,
                                        &err);
  ASSERT_EQ(status, 0) << err;
  EXPECT_EQ(Lines(stored), a) << "the file's record track:\n" << stored;
  // The file alone: the replay takes the trigger, seed and points from the
  // settings recorded in it, and the rig from its attachment.
  const std::string replayed = RunCommand({"bash", Script("replay.sh"), file}, &status, &err);
  ASSERT_EQ(status, 0) << err;
  EXPECT_EQ(err.find("differs"), std::string::npos) << err;
  const std::vector<std::string> b = Lines(replayed);
  ASSERT_EQ(b.size(), a.size()) << replayed;
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(WithoutRunningTime(b[i]), WithoutRunningTime(a[i]));
  g_remove(file.c_str());
  g_rmdir(dir);
  g_free(dir);
}

TEST(RecordingInterrupted, IsStillAPlayableFileWithItsRecords) {
  gchar* dir = g_dir_make_tmp("mcv-recording-XXXXXX", nullptr);
  const std::string file = std::string(dir) + "/interrupted.mkv";
  const std::string script = Script("record.sh");
  const char* argv[] = {"bash",
                        script.c_str(),
                        "--synthetic",
                        "--format",
                        "GRAY8",
                        "--points",
                        "20000",
                        "--latency",
                        "3000000000",
                        "--measure",
                        "sync-tolerance=99000000 min-views=5",
                        file.c_str(),
                        nullptr};
  GPid pid = 0;
  gint out_fd = -1;
  GError* error = nullptr;
  ASSERT_TRUE(
      g_spawn_async_with_pipes(nullptr, const_cast<gchar**>(argv), nullptr,
                               (GSpawnFlags)(G_SPAWN_SEARCH_PATH | G_SPAWN_DO_NOT_REAP_CHILD),
                               nullptr, nullptr, &pid, nullptr, &out_fd, nullptr, &error))
      << (error ? error->message : "");
  // Wait for two records on stdout (the script has exec'd gst-launch by then).
  std::string seen;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(90);
  while (Lines(seen).size() < 2 && std::chrono::steady_clock::now() < deadline) {
    char buf[4096];
    const ssize_t n = read(out_fd, buf, sizeof buf);
    if (n <= 0) break;
    seen.append(buf, n);
  }
  ASSERT_GE(Lines(seen).size(), 2u) << seen;
  ASSERT_EQ(kill(pid, SIGINT), 0);
  // Drain stdout until gst-launch has finished the file and exited.
  for (;;) {
    char buf[4096];
    const ssize_t n = read(out_fd, buf, sizeof buf);
    if (n <= 0) break;
    seen.append(buf, n);
  }
  close(out_fd);
  int wait_status = 0;
  ASSERT_EQ(waitpid(pid, &wait_status, 0), pid);
  g_spawn_close_pid(pid);
  EXPECT_TRUE(WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0)
      << "gst-launch -e turns SIGINT into end-of-stream and exits cleanly: " << wait_status;

  // The file plays to the end, and holds every record printed before the end.
  int status = 0;
  std::string err;
  const std::string stored = RunCommand({"bash", Script("replay.sh"), "--recorded", file}, &status,
                                        &err);
  EXPECT_EQ(status, 0) << err;
  EXPECT_EQ(stored, seen);
  const std::string replayed = RunCommand(
      {"bash", Script("replay.sh"), "--points", "20000", "--measure",
       "sync-tolerance=99000000 min-views=5", file, Rig()},
      &status, &err);
  EXPECT_EQ(status, 0) << err;
  const std::vector<std::string> a = Lines(seen), b = Lines(replayed);
  ASSERT_EQ(b.size(), a.size()) << "live:\n" << seen << "replayed:\n" << replayed;
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(WithoutRunningTime(b[i]), WithoutRunningTime(a[i]));
  g_remove(file.c_str());
  g_rmdir(dir);
  g_free(dir);
}

}  // namespace

int main(int argc, char** argv) {
  gst_init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
