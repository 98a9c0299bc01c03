// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// combine=passage as a user runs it: pipelines/measure-sequence.sh
// --combine passage on the development belt sequence (../shared/data/dev,
// seq/d1_ball_egg_egg: an egg, the paper's ball and a second egg, 640x480
// JPEG at 30 fps) through silhouettesegment background=<the empty belt>,
// against each object's exact volume (seq_ground_truth.json), and the same
// run with combine=median, whose volumes the passage records carry as
// set-volume.
//
// Tolerance: issue 13's bounds, -2 % ... +5 % per object and a mean absolute
// error of at most 2 %, widened by three of each record's standard errors
// (about 0.1 % at 100,000 points). Through the element (jpegdec,
// videoconvert, silhouettesegment) the passage measured +1.0 %, +2.4 % and
// +2.5 % (mean 1.96 %: the mean is the bound that can fail; the library's
// own decoding gives -1.3 ... +1.4 %, docs/ACCURACY.md); the sets' median
// is +5.7 % ... +9.4 % and fails the bounds, so the test fails when the
// passage falls back to the median.
#include <glib.h>
#include <gtest/gtest.h>

#include "core/calibration.h"
#include "core/record.h"
#include "devdata.h"
#include "run_command.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace {

using mcv::test::Env;
using mcv::test::RunCommand;

std::vector<mcv::MeasurementRecord> Records(const std::string& out) {
  std::vector<mcv::MeasurementRecord> records;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] != '{') continue;
    mcv::MeasurementRecord r;
    std::string error;
    EXPECT_TRUE(mcv::RecordFromJson(line, &r, &error)) << error << ": " << line;
    records.push_back(r);
  }
  return records;
}

class PassageSequence : public ::testing::Test {
 protected:
  void SetUp() override {
    dev_ = Env("MCV_DEV_DATA");
    if (dev_.empty() || !g_file_test((dev_ + "/seq_ground_truth.json").c_str(), G_FILE_TEST_EXISTS))
      GTEST_SKIP() << "development data not present (MCV_DEV_DATA=" << dev_ << ")";
    cams_ = mcv::devdata::LoadNamedCameras(dev_ + "/gt_cameras_seq.yml");
    ASSERT_EQ(cams_.size(), 5u);
    std::vector<mcv::Camera> rig;
    for (const mcv::devdata::DevCamera& c : cams_) rig.push_back(c.camera);
    rig_ = std::string(g_get_tmp_dir()) + "/mcv-passage-seq-rig-" + std::to_string(getpid()) +
           ".yml";
    mcv::SaveRig(rig_, rig);
    seq_ = mcv::devdata::LoadSequence(dev_);
  }
  void TearDown() override {
    if (!rig_.empty()) std::remove(rig_.c_str());
  }

  // measure-sequence.sh on the sequence with extra options.
  std::vector<mcv::MeasurementRecord> Run(const std::vector<std::string>& options,
                                          std::string* err) {
    std::vector<std::string> argv = {
        "bash", Env("MCV_SOURCE_ROOT") + "/pipelines/measure-sequence.sh", "--framerate", "30"};
    std::string bgs;
    for (const mcv::devdata::DevCamera& c : cams_)
      bgs += (bgs.empty() ? "" : ",") + mcv::devdata::SequenceBackground(dev_, c.FileName());
    argv.push_back("--backgrounds");
    argv.push_back(bgs);
    for (const std::string& o : options) argv.push_back(o);
    argv.push_back(rig_);
    for (const mcv::devdata::DevCamera& c : cams_)
      argv.push_back(dev_ + "/seq/" + seq_.id + "/" + c.FileName() + "/frame_%03d.jpg");
    int status = 0;
    const std::string out = RunCommand(argv, &status, err);
    EXPECT_EQ(status, 0) << *err << out;
    return Records(out);
  }

  std::string dev_, rig_;
  std::vector<mcv::devdata::DevCamera> cams_;
  mcv::devdata::DevSequence seq_;
};

TEST_F(PassageSequence, EveryObjectWithinTwoPercentBelowToFiveAbove) {
  std::string err;
  const std::vector<mcv::MeasurementRecord> passage = Run({"--combine", "passage"}, &err);
  EXPECT_NE(err.find("combine=passage"), std::string::npos) << err;
  // The same sets combined by their median (the script's default).
  const std::vector<mcv::MeasurementRecord> median = Run({}, &err);
  ASSERT_EQ(passage.size(), seq_.objects.size());
  ASSERT_EQ(median.size(), seq_.objects.size());
  double abs_sum = 0, se_sum = 0;
  for (size_t k = 0; k < passage.size(); ++k) {
    const mcv::MeasurementRecord& r = passage[k];
    const double exact = seq_.objects[k].volume_mm3;
    const double err_pct = 100 * (r.estimate.volume_mm3 / exact - 1);
    const double se_pct = 100 * r.estimate.stderr_mm3 / exact;
    const double median_pct = 100 * (r.set_volume_mm3 / exact - 1);
    std::printf(
        "%s %d: exact %.3f cm^3, passage %.3f +- %.3f (%+.2f %%), set median %.3f "
        "(%+.2f %%), %d views of %zu sets, alignment residual %.4f mm\n",
        seq_.objects[k].object.c_str(), seq_.objects[k].index, exact / 1e3, r.volume_cm3(),
        r.stderr_cm3(), err_pct, r.set_volume_mm3 / 1e3, median_pct, r.views_used, r.sets.size(),
        r.alignment_residual_mm);
    EXPECT_EQ(r.object_id, static_cast<int64_t>(k));
    EXPECT_TRUE(r.note.empty()) << "the passage fell back: " << r.note;
    ASSERT_GT(r.views_used, 0) << "not a passage record";
    EXPECT_EQ(r.views, 5);
    EXPECT_GE(r.alignment_residual_mm, 0);
    EXPECT_LT(r.alignment_residual_mm, 0.25) << "the issue's alignment bound";
    EXPECT_GE(err_pct, -2 - 3 * se_pct) << seq_.objects[k].object;
    EXPECT_LE(err_pct, 5 + 3 * se_pct) << seq_.objects[k].object;
    abs_sum += std::abs(err_pct);
    se_sum += se_pct;
    // set-volume is what combine=median reports for the same object.
    EXPECT_EQ(median[k].object_id, r.object_id);
    EXPECT_NEAR(r.set_volume_mm3, median[k].estimate.volume_mm3,
                1e-6 * median[k].estimate.volume_mm3);
    EXPECT_LT(median[k].views_used, 0) << "combine=median records have no passage fields";
  }
  const double mae = abs_sum / passage.size();
  std::printf("mean absolute error %.2f %%\n", mae);
  EXPECT_LE(mae, 2 + 3 * se_sum / passage.size());
}

TEST_F(PassageSequence, CombineNeedsPerObject) {
  std::string err;
  std::vector<std::string> argv = {
      "bash",      Env("MCV_SOURCE_ROOT") + "/pipelines/measure-sequence.sh",
      "--trigger", "every-set",
      "--combine", "passage",
      rig_,        "a%d.png",
      "b%d.png"};
  int status = 0;
  RunCommand(argv, &status, &err);
  EXPECT_NE(status, 0);
  EXPECT_NE(err.find("--combine passage needs --trigger per-object"), std::string::npos) << err;
  argv = {"bash",      Env("MCV_SOURCE_ROOT") + "/pipelines/measure-sequence.sh",
          "--combine", "hull",
          rig_,        "a%d.png",
          "b%d.png"};
  RunCommand(argv, &status, &err);
  EXPECT_NE(status, 0);
  EXPECT_NE(err.find("--combine must be median, mean or passage, not 'hull'"), std::string::npos)
      << err;
}

}  // namespace
