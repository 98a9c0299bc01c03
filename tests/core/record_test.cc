// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// The record's one list of fields (core/record.h) against docs/RECORD.md's
// table, and RecordFromJson against ToJson: every golden line reads back to
// itself, and malformed lines are refused with a reason.
#include "core/record.h"

#include "calib/fingerprint.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace mcv {
namespace {

std::string SourceRoot() {
  const char* root = std::getenv("MCV_SOURCE_ROOT");
  return root ? root : ".";
}

// Collects the names VisitFields shows, in order.
class NameList : public RecordFieldVisitor {
 public:
  std::vector<std::string> names;
  void Number(const char* n, double&, bool*) override { names.push_back(n); }
  void Count(const char* n, uint64_t&) override { names.push_back(n); }
  void SmallCount(const char* n, int&) override { names.push_back(n); }
  void IntegerOrNull(const char* n, int64_t&) override { names.push_back(n); }
  void TimeOrNull(const char* n, int64_t&) override { names.push_back(n); }
  void Flag(const char* n, bool&) override { names.push_back(n); }
  void Text(const char* n, std::string&, bool*) override { names.push_back(n); }
  void Names(const char* n, std::vector<std::string>&) override { names.push_back(n); }
  void BoxField(const char* n, Box&) override { names.push_back(n); }
  void SetList(const char* n, std::vector<uint64_t>&, bool*) override { names.push_back(n); }
};

// A record that holds every optional field.
MeasurementRecord Full() {
  MeasurementRecord r;
  r.estimate.volume_mm3 = 123456.789;
  r.estimate.raw_volume_mm3 = 120000.5;
  r.estimate.stderr_mm3 = 250.25;
  r.estimate.adjustment = 1.0288;
  r.estimate.points = 65536;
  r.estimate.hits = 30000;
  r.estimate.box = {-10.5, 20.25, -3, 4, 0, 79.125};
  r.estimate.box_volume_mm3 = 20000.0 / 3.0;
  r.views = 5;
  r.complete = true;
  r.object_id = 7;
  r.set_index = 12;
  r.pts_ns = 400000000;
  r.running_time_ns = 400000001;
  r.density_g_cm3 = 0.93;
  r.missing = {"sink_1"};
  r.incomplete_views = {"sink_2", "sink_3"};
  r.shared_views = {"sink\t\"4\"\\"};
  r.inconsistent_views = {std::string("a\x01\x1f\x7f\xc3\xa9", 6)};
  r.sampler = "sobol";
  r.bounds = "tight";
  r.views_used = 140;
  r.alignment_residual_mm = 0.0375;
  r.set_volume_mm3 = 131000.25;
  r.note = "never fully in view\n";
  r.id = "line 2/2026-12-21T20:31:14.123456Z/12/7";
  r.utc = "2026-12-21T20:31:14.123456Z";
  r.lane = "line 2";
  r.software = "0.1.0";
  r.seed = 18446744073709551615u;
  r.calibration = "5d41402abc4b2a76b9719d911017c592";
  r.sets = {10, 11, 12};
  r.spread_mm3 = 1234.5;
  return r;
}

// The field names of docs/RECORD.md's table (its first column; a cell may
// name several, as "`sampler`, `bounds`").
std::set<std::string> DocumentedFields() {
  std::ifstream doc(SourceRoot() + "/docs/RECORD.md");
  EXPECT_TRUE(doc) << "cannot read docs/RECORD.md under " << SourceRoot();
  std::set<std::string> names;
  std::string line;
  bool in_table = false;
  while (std::getline(doc, line)) {
    if (line.rfind("| field |", 0) == 0) {
      in_table = true;
      continue;
    }
    if (!in_table) continue;
    if (line.empty() || line[0] != '|') break;
    if (line.rfind("| ---", 0) == 0) continue;
    const std::string cell = line.substr(1, line.find('|', 1) - 1);
    for (size_t p = cell.find('`'); p != std::string::npos; p = cell.find('`', p)) {
      const size_t end = cell.find('`', p + 1);
      if (end == std::string::npos) break;
      names.insert(cell.substr(p + 1, end - p - 1));
      p = end + 1;
    }
  }
  return names;
}

TEST(RecordFields, AreTheFieldsOfRecordMd) {
  NameList list;
  VisitFields(Full(), list);
  const std::set<std::string> visited(list.names.begin(), list.names.end());
  EXPECT_EQ(visited.size(), list.names.size()) << "a field visited twice";
  EXPECT_EQ(visited, DocumentedFields());
}

TEST(RecordFields, OptionalFieldsOnlyWhenHeld) {
  NameList list;
  VisitFields(MeasurementRecord(), list);
  const std::set<std::string> visited(list.names.begin(), list.names.end());
  const char* const optional[] = {
      "mass", "sets", "spread", "views-used", "alignment-residual", "set-volume", "note"};
  for (const char* name : optional) EXPECT_EQ(visited.count(name), 0u) << name;
  EXPECT_EQ(visited.size() + std::size(optional), DocumentedFields().size());
}

TEST(RecordFromJson, ReadsEveryGoldenLineBackToItself) {
  const std::filesystem::path dir = SourceRoot() + "/tests/golden/records";
  int lines = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".jsonl") continue;
    std::ifstream in(entry.path());
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      ++lines;
      MeasurementRecord r;
      std::string error;
      ASSERT_TRUE(RecordFromJson(line, &r, &error)) << entry.path() << ": " << error;
      EXPECT_EQ(r.ToJson(), line) << entry.path();
    }
  }
  EXPECT_GE(lines, 20);
}

TEST(RecordFromJson, RoundTripsRecordsOfEveryShape) {
  std::vector<MeasurementRecord> shapes = {MeasurementRecord(), Full()};
  MeasurementRecord odd = Full();
  odd.estimate.volume_mm3 = std::numeric_limits<double>::quiet_NaN();  // mass null too
  odd.estimate.stderr_mm3 = HUGE_VAL;
  odd.estimate.raw_volume_mm3 = 1e-320;
  odd.estimate.box.z_u = -HUGE_VAL;
  odd.estimate.points = 0;
  odd.object_id = -1;
  odd.pts_ns = -1;
  odd.spread_mm3 = 0;
  shapes.push_back(odd);
  MeasurementRecord huge = Full();
  huge.spread_mm3 = HUGE_VAL;  // prints null
  huge.estimate.adjustment = -HUGE_VAL;
  huge.sets = {0, UINT64_MAX};
  huge.pts_ns = INT64_MAX;
  huge.object_id = INT64_MAX;
  huge.estimate.points = UINT64_MAX;
  shapes.push_back(huge);
  MeasurementRecord tiny = Full();
  tiny.estimate.volume_mm3 = 3e-3;
  tiny.density_g_cm3 = 5e-324;  // a mass of 0 from a density that is not
  shapes.push_back(tiny);
  MeasurementRecord zero = Full();
  zero.estimate.volume_mm3 = 0;
  zero.estimate.box_volume_mm3 = 1.7e308;
  shapes.push_back(zero);
  for (double v : {0.1, 1.0 / 3.0, 215915.47837264835, 9.999999999999999e-5, -42.0})
    for (double d : {0.93, 1e-300, 7.0, 1e300}) {
      MeasurementRecord r = Full();
      r.estimate.volume_mm3 = v;
      r.density_g_cm3 = d;
      shapes.push_back(r);
    }
  for (const MeasurementRecord& shape : shapes) {
    const std::string line = shape.ToJson();
    MeasurementRecord r;
    std::string error;
    ASSERT_TRUE(RecordFromJson(line, &r, &error)) << line << ": " << error;
    EXPECT_EQ(r.ToJson(), line);
  }
  MeasurementRecord r;
  ASSERT_TRUE(RecordFromJson(Full().ToJson(), &r, nullptr));
  EXPECT_EQ(r.note, Full().note);
  EXPECT_EQ(r.inconsistent_views, Full().inconsistent_views);
  EXPECT_EQ(r.sets, Full().sets);
  EXPECT_EQ(r.object_id, 7);
}

// `line` is refused with an error that holds `what`.
void ExpectRefused(const std::string& line, const std::string& what,
                   RecordJson mode = RecordJson::kExact) {
  MeasurementRecord r;
  std::string error;
  EXPECT_FALSE(RecordFromJson(line, &r, &error, mode)) << line;
  EXPECT_NE(error.find(what), std::string::npos) << line << " gave: " << error;
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return p == std::string::npos ? s : s.replace(p, from.size(), to);
}

TEST(RecordFromJson, RefusesMalformedLinesNamingWhy) {
  const std::string good = Full().ToJson();
  ExpectRefused("", "expected '{'");
  ExpectRefused("{", "expected a key");
  ExpectRefused(good + "x", "text after the object");
  ExpectRefused(good.substr(0, good.size() - 1), "expected ',' or '}'");
  // The good line with one field spoiled: the text replaced, its
  // replacement, what the error must say.
  struct Spoiled {
    const char* from;
    const char* to;
    const char* what;
  };
  const Spoiled spoiled[] = {
      {"\"views\":5", "\"views\":\"5\"", "views: not an integer"},
      {"\"points\":65536", "\"points\":-1", "points: not a count"},
      {"\"points\":65536", "\"points\":99999999999999999999",
       "points: 99999999999999999999 is out of range"},
      {"\"hits\":30000", "\"hits\":30001", "hit-fraction: not hits"},
      {"\"complete\":true", "\"complete\":1", "complete: not true"},
      {"\"sampler\":", "\"sampler\":1,\"x\":", "sampler: not a string"},
      {",\"set\":12", "", "set: missing"},
      {"\"set\":12", "\"set\":12,\"set\":12", "set: twice"},
      {"\"set\":12", "\"set\":12,\"colour\":1", "\"colour\": not a field"},
      {"\"volume\":123.456789", "\"volume\":1e999", "out of range"},
      {"\"volume\":123.456789", "\"volume\":01", "leading 0"},
      {"\"volume\":123.456789", "\"volume\":1.", "after '.'"},
      {"\"volume\":123.456789", "\"volume\":1e306", "volume: a volume beyond"},
      {"\"box\":[", "\"box\":[1,", "box: not an array of 6"},
      {"\"missing\":[\"sink_1\"]", "\"missing\":[1]", "missing: not a string"},
      {"\"missing\":[\"sink_1\"]", "\"missing\":[[]]", "an array in an array"},
      {"\"sets\":[10,11,12]", "\"sets\":[]", "sets: empty"},
      {"\"seed\":18446744073709551615", "\"seed\":18446744073709551616",
       "seed: 18446744073709551616 is out of range"},
      {"\"lane\":\"line 2\"", "\"lane\":2", "lane: not a string"},
      {",\"utc\":\"2026-12-21T20:31:14.123456Z\"", "", "utc: missing"},
      {"\"sets\":[10,11,12]", "\"sets\":[1.5]", "sets: not a count"},
      {"\"spread\":1.2345", "\"spread\":-1", "spread: negative"},
      {"\"note\":\"never fully in view\\n\"", "\"note\":\"\"", "note: empty"},
      {"\"sink_1\"", "\"sink\\q\"", "an unknown escape"},
      {"\"sink_1\"", "\"sink\\u12\"", "four hex digits"},
      {"\"sink_1\"", "\"sink\\ud800\"", "a surrogate"},
      {"\"sink_1\"", "\"sink\n\"", "a control character"},
      {"\"sink_1\"", "\"sink", ""},
  };
  for (const Spoiled& c : spoiled) ExpectRefused(Replace(good, c.from, c.to), c.what);
  MeasurementRecord no_volume = Full();
  no_volume.estimate.volume_mm3 = 0;
  ExpectRefused(Replace(no_volume.ToJson(), "\"mass\":0", "\"mass\":5"),
                "mass: no density gives it");
  ExpectRefused("{\"volume\":\"big\"}", "volume: not a number", RecordJson::kPartial);
}

TEST(RecordFromJson, PartialLinesLeaveAbsentFieldsUnknown) {
  MeasurementRecord r;
  std::string error;
  ASSERT_TRUE(RecordFromJson("{ \"volume\" : 105 , \"colour\": [\"red\"], \"hits\": 3 }", &r,
                             &error, RecordJson::kPartial))
      << error;
  EXPECT_DOUBLE_EQ(r.volume_cm3(), 105);
  EXPECT_TRUE(std::isnan(r.raw_volume_cm3()));
  EXPECT_EQ(r.object_id, -1);
  EXPECT_EQ(r.estimate.hits, 3u);
  EXPECT_FALSE(r.has_mass());
  ExpectRefused("{\"volume\":105}", "stderr: missing");
}

TEST(RecordIdentity, FormatUtcIsIso8601WithMicroseconds) {
  EXPECT_EQ(FormatUtc(0), "1970-01-01T00:00:00.000000Z");
  EXPECT_EQ(FormatUtc(1), "1970-01-01T00:00:00.000001Z");
  EXPECT_EQ(FormatUtc(-1), "1969-12-31T23:59:59.999999Z");
  // 2026-12-21T20:31:14.123456Z, and a leap day.
  EXPECT_EQ(FormatUtc(1797885074123456LL), "2026-12-21T20:31:14.123456Z");
  EXPECT_EQ(FormatUtc(951782400000000LL), "2000-02-29T00:00:00.000000Z");
  EXPECT_EQ(FormatUtc(4107542399999999LL), "2100-02-28T23:59:59.999999Z");
  EXPECT_EQ(FormatUtc(INT64_MAX), "9999-12-31T23:59:59.999999Z");
  EXPECT_EQ(FormatUtc(INT64_MIN), "0000-01-01T00:00:00.000000Z");
}

TEST(RecordIdentity, IdsAreUniquePerSetAndObject) {
  MeasurementRecord a;
  a.lane = "lane1";
  a.utc = "2026-12-21T20:31:14.123456Z";
  a.set_index = 4;
  std::vector<MeasurementRecord> set = {a, a, a};  // three objects of one set, every-set
  MeasurementRecord next = a;
  next.set_index = 5;
  set.push_back(next);
  AssignRecordIds(&set);
  EXPECT_EQ(set[0].id, "lane1/2026-12-21T20:31:14.123456Z/4/0");
  EXPECT_EQ(set[1].id, "lane1/2026-12-21T20:31:14.123456Z/4/1");
  EXPECT_EQ(set[2].id, "lane1/2026-12-21T20:31:14.123456Z/4/2");
  EXPECT_EQ(set[3].id, "lane1/2026-12-21T20:31:14.123456Z/5/0");
  // Per-object records: the object's id, whichever set represents it.
  std::vector<MeasurementRecord> objects = {a, a};
  objects[0].object_id = 7;
  objects[1].object_id = 9;
  AssignRecordIds(&objects);
  EXPECT_EQ(objects[0].id, "lane1/2026-12-21T20:31:14.123456Z/4/7");
  EXPECT_EQ(objects[1].id, "lane1/2026-12-21T20:31:14.123456Z/4/9");
}

Camera TestCamera() {
  Camera c;
  c.width = 640;
  c.height = 480;
  c.K = cv::Matx33d(800, 0, 320, 0, 800, 240, 0, 0, 1);
  c.distortion = {-0.1, 0.01, 0, 0, 0};
  c.R = cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1);
  c.t = cv::Vec3d(0, 0, 600);
  return c;
}

TEST(RecordIdentity, CanonicalCamerasIgnoreHowTheNumbersWereWritten) {
  const Camera c = TestCamera();
  const std::string text = CanonicalCameras({&c});
  EXPECT_EQ(text,
            "camera 0\nsize 640 480\n"
            "K 800.000000 0.000000 320.000000 0.000000 800.000000 240.000000 0.000000 0.000000 "
            "1.000000\n"
            "distortion -0.100000000 0.010000000\n"
            "R 1.000000000 0.000000000 0.000000000 0.000000000 -1.000000000 0.000000000 "
            "0.000000000 0.000000000 -1.000000000\n"
            "t 0.000000 0.000000 600.000000\n");
  // A rotation made from a rotation vector (zeros off by 1e-17, signs of
  // zero), the distortion as 14 coefficients, another reprojection error.
  Camera same = c;
  same.R(0, 1) = 1e-17;
  same.R(1, 0) = -1e-17;
  same.R(2, 1) = -0.0;
  same.distortion.resize(14, 0.0);
  same.rms_reprojection_error = 0.3;
  EXPECT_EQ(CanonicalCameras({&same}), text);
  // Any number that matters changes it: focal length, size, pose, lens.
  for (int k = 0; k < 5; ++k) {
    Camera other = c;
    if (k == 0) other.K(0, 0) += 0.001;
    if (k == 1) other.width = 641;
    if (k == 2) other.t[2] += 0.001;
    if (k == 3) other.distortion.push_back(1e-6);
    if (k == 4) other.R = cv::Matx33d(0, 1, 0, 1, 0, 0, 0, 0, -1);
    EXPECT_NE(CanonicalCameras({&other}), text) << k;
  }
  // The order of the cameras, and a camera not known yet.
  Camera second = c;
  second.t[0] = 100;
  EXPECT_NE(CanonicalCameras({&c, &second}), CanonicalCameras({&second, &c}));
  EXPECT_EQ(CanonicalCameras({&c, nullptr}), text + "camera 1 none\n");
}

}  // namespace
}  // namespace mcv
