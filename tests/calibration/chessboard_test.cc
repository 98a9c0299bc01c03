// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Unit tests of lib/calib: the board's frame, the orientation check on
// rendered views from both sides of the belt, the renderer itself, the
// intrinsic calibration's outlier rejection, the world frame.
#include "calib/board_render.h"
#include "calib/calibrate.h"
#include "calib/chessboard.h"
#include "synthetic_rig.h"
#include "calib_test_util.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace mcv {
namespace {

TEST(BoardSpec, CornersFollowTheWorldFrame) {
  BoardSpec b{9, 6, 25};
  const std::vector<cv::Point3f> p = b.ObjectPoints();
  ASSERT_EQ(p.size(), 54u);
  EXPECT_EQ(p[0], cv::Point3f(0, 0, 0));
  EXPECT_EQ(p[1], cv::Point3f(25, 0, 0));   // along the row: +x
  EXPECT_EQ(p[9], cv::Point3f(0, -25, 0));  // next row: -y
  EXPECT_EQ(p[53], cv::Point3f(200, -125, 0));
  // x (along the row) cross (-y, towards the next row) points into the
  // belt: z = x cross y is up, so the frame is right-handed with z up.
  const cv::Vec3f x = cv::Vec3f(p[1] - p[0]), row = cv::Vec3f(p[9] - p[0]);
  EXPECT_LT(x.cross(row)[2], 0);
  EXPECT_TRUE(BoardSpec::SquareIsBlack(-1, -1));
  EXPECT_TRUE(BoardSpec::SquareIsBlack(0, 0));
  EXPECT_FALSE(BoardSpec::SquareIsBlack(-1, 0));
}

TEST(BoardSpec, ParseAndProblems) {
  const BoardSpec b = ParseBoardSize("9x6", 25);
  EXPECT_EQ(b.cols, 9);
  EXPECT_EQ(b.rows, 6);
  EXPECT_TRUE(b.Problem().empty());
  for (const char* bad : {"9by6", "x6", "9x", "9x6x2", "", "nine"})
    EXPECT_THROW(ParseBoardSize(bad, 25), std::invalid_argument) << bad;
  EXPECT_NE(ParseBoardSize("8x6", 25).Problem().find("odd"), std::string::npos);
  EXPECT_NE(ParseBoardSize("9x6", 0).Problem().find("square size"), std::string::npos);
  EXPECT_NE(ParseBoardSize("9x6", -3).Problem().find("square size"), std::string::npos);
  EXPECT_FALSE(ParseBoardSize("2x5", 25).Problem().empty());
}

// A camera 350 mm from the board's middle, looking down at 45 degrees from
// the given azimuth: cameras on opposite sides of the belt see the board
// turned by 180 degrees.
Camera Looking(double azimuth_deg, const BoardSpec& b) {
  const double az = azimuth_deg * 3.14159265358979323846 / 180, el = 0.8;
  const cv::Vec3d mid(b.square_mm * (b.cols - 1) / 2, -b.square_mm * (b.rows - 1) / 2, 0);
  const cv::Vec3d c = mid + 350 * cv::Vec3d(std::cos(el) * std::cos(az),
                                            std::cos(el) * std::sin(az), std::sin(el));
  const cv::Vec3d z = cv::normalize(mid - c), x = cv::normalize(z.cross(cv::Vec3d(0, 0, 1))),
                  y = z.cross(x);
  Camera cam;
  cam.width = 960;
  cam.height = 600;
  cam.K = cv::Matx33d(800, 0, 480, 0, 800, 300, 0, 0, 1);
  cam.R = cv::Matx33d(x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2]);
  cam.t = -(cam.R * c);
  return cam;
}

class Orientation : public ::testing::TestWithParam<std::tuple<double, Detector>> {};

TEST_P(Orientation, FirstCornerIsTheWorldOriginFromEverySide) {
  const auto [azimuth, detector] = GetParam();
  for (const BoardSpec& b : {BoardSpec{9, 6, 20}, BoardSpec{8, 5, 22}}) {
    const Camera cam = Looking(azimuth, b);
    const cv::Mat img = RenderBoard(cam, b, BoardPose{});
    const Detection det = DetectBoard(img, b, detector);
    ASSERT_TRUE(det.found) << det.note;
    EXPECT_TRUE(det.orientation_verified) << det.note;
    EXPECT_GT(det.orientation_score, 0.9);
    const std::vector<cv::Point3f> object = b.ObjectPoints();
    double worst = 0;
    for (size_t i = 0; i < object.size(); ++i) {
      cv::Point2d px;
      ASSERT_TRUE(cam.ImgFromWorld({object[i].x, object[i].y, object[i].z}, &px));
      worst = std::max(worst, cv::norm(cv::Point2d(det.corners[i]) - px));
    }
    // Every corner where the truth puts it: the order is the board's own.
    EXPECT_LT(worst, 0.25) << b.cols << "x" << b.rows << " azimuth " << azimuth << " reordered '"
                           << det.reordered << "'";
    // The order checks undo any wrong order handed to them.
    EXPECT_GT(Handedness(b, det.corners), 0);
    EXPECT_LT(Handedness(b, MirroredOrder(b, det.corners)), 0);
    EXPECT_LT(OrientationScore(img, b, ReversedOrder(b, det.corners)), -0.9);
    EXPECT_GT(Handedness(b, ReversedOrder(b, det.corners)), 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Sides, Orientation,
                         ::testing::Combine(::testing::Values(0.0, 90.0, 180.0, 270.0, 35.0),
                                            ::testing::Values(Detector::kClassic,
                                                              Detector::kSectorBased)));

TEST(Detect, SubGridOfABiggerBoardIsRejected) {
  const BoardSpec printed{10, 7, 18}, claimed{9, 6, 18};
  const Camera cam = Looking(20, printed);
  const cv::Mat img = RenderBoard(cam, printed, BoardPose{});
  EXPECT_TRUE(DetectBoard(img, printed).found);
  const Detection det = DetectBoard(img, claimed);
  EXPECT_FALSE(det.found);
  EXPECT_FALSE(det.note.empty());
}

TEST(Detect, NoBoardIsNotFound) {
  const BoardSpec b{9, 6, 20};
  Camera cam = Looking(0, b);
  BoardPose away;
  away.t = cv::Vec3d(2000, 0, 0);  // off the belt, out of view
  const Detection det = DetectBoard(RenderBoard(cam, b, away), b);
  EXPECT_FALSE(det.found);
  EXPECT_NE(det.note.find("no 9x6 chessboard"), std::string::npos);
}

// An under-exposed view (whites near 100 of 255, as cam1's intr_03.png of
// the development renders): OpenCV's quick check, at fixed grey levels,
// refuses it, but the board is whole and both detectors find it.
TEST(Detect, UnderExposedBoardIsFound) {
  const BoardSpec b{9, 6, 20};
  for (double azimuth : {0.0, 150.0}) {
    const Camera cam = Looking(azimuth, b);
    BoardRenderOptions dim;
    dim.black = 24;
    dim.white = 96;
    dim.belt = 16;
    dim.far = 5;
    dim.noise_sigma = 1.5;
    const cv::Mat img = RenderBoard(cam, b, BoardPose{}, dim);
    cv::Mat grey, small;
    cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
    cv::resize(grey, small, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    EXPECT_FALSE(cv::checkChessboard(small, b.PatternSize())) << "the quick check takes it now";
    for (Detector detector : {Detector::kAuto, Detector::kClassic, Detector::kSectorBased}) {
      const Detection det = DetectBoard(img, b, detector);
      ASSERT_TRUE(det.found) << det.note << " azimuth " << azimuth;
      EXPECT_TRUE(det.orientation_verified) << det.note;
      EXPECT_LT(ReprojectionRms(cam, b, det.corners), 0.15);
    }
  }
}

TEST(Render, SquaresEdgesAndBelt) {
  const BoardSpec b{9, 6, 20};
  const Camera cam = Looking(60, b);
  BoardRenderOptions opt;
  opt.noise_sigma = 0;
  const cv::Mat img = RenderBoard(cam, b, BoardPose{}, opt);
  ASSERT_EQ(img.type(), CV_8UC3);
  auto grey_at = [&](const cv::Vec3d& X) {
    cv::Point2d px;
    EXPECT_TRUE(cam.ImgFromWorld(X, &px));
    const cv::Point p = Camera::PixelOf(px);
    return static_cast<int>(img.at<cv::Vec3b>(p)[0]);
  };
  const double s = b.square_mm;
  EXPECT_EQ(grey_at({-0.5 * s, 0.5 * s, 0}), 25);  // black beyond the first corner
  EXPECT_EQ(grey_at({0.5 * s, 0.5 * s, 0}), 215);  // white next to it
  EXPECT_EQ(grey_at({0.5 * s, -0.5 * s, 0}), 25);  // inner square (0, 0) black
  EXPECT_EQ(grey_at({-s - 7, -2 * s, 0}), 215);    // white margin
  EXPECT_EQ(grey_at({-s - 40, -2 * s, 0}), 38);    // the belt beyond the card
  // Anti-aliasing: a pixel whose centre sits on an edge is in between.
  cv::Point2d on_edge;
  cam.ImgFromWorld({3 * s, -2.5 * s, 0}, &on_edge);
  // Find the pixel nearest the edge point: its value must be intermediate.
  int between = 0;
  for (int dx = -1; dx <= 1; ++dx) {
    const int g = img.at<cv::Vec3b>(Camera::PixelOf(on_edge) + cv::Point(dx, 0))[0];
    if (g > 35 && g < 205) ++between;
  }
  EXPECT_GE(between, 1);
}

TEST(Render, DistortionBendsStraightEdgesAsTheCameraDoes) {
  // The corners of a board rendered through a distorting lens are found
  // where the camera's own projection puts them.
  const BoardSpec b{9, 6, 20};
  Camera cam = Looking(0, b);
  cam.distortion = {-0.25, 0.08, 0.001, -0.001, 0};
  const cv::Mat img = RenderBoard(cam, b, BoardPose{});
  const Detection det = DetectBoard(img, b);
  ASSERT_TRUE(det.found);
  EXPECT_LT(ReprojectionRms(cam, b, det.corners), 0.15);
}

TEST(Intrinsics, OutlierIsLeftOutAndNamed) {
  const BoardSpec b = test::SyntheticBoard();
  const std::vector<Camera> rig = test::SyntheticRig(b);
  const Camera& cam = rig[2];
  std::vector<BoardView> views;
  const std::vector<BoardPose> poses = test::HandHeldPoses(cam, b);
  BoardRenderOptions opt;
  opt.draw_belt = false;
  opt.supersample = 3;
  for (size_t k = 0; k < poses.size(); ++k) {
    opt.seed = k + 1;
    views.push_back(
        {"view" + std::to_string(k), DetectBoard(RenderBoard(cam, b, poses[k], opt), b)});
    ASSERT_TRUE(views.back().detection.found);
  }
  // A view taken through another lens (as when a capture from another
  // camera slips into the folder): consistent on its own, not with the rest.
  Camera other = cam;
  other.K(0, 0) *= 0.9;
  other.K(1, 1) *= 0.9;
  other.distortion = {0.15, 0, 0, 0, 0};
  views.insert(views.begin() + 4,
               BoardView{"stray", DetectBoard(RenderBoard(other, b, poses[1], opt), b)});
  ASSERT_TRUE(views[4].detection.found);
  // And one where the board is not found.
  views.push_back({"empty", Detection{}});

  const IntrinsicResult r = CalibrateIntrinsics(views, b, {cam.width, cam.height});
  EXPECT_EQ(r.used, 12);
  EXPECT_FALSE(r.views[4].used);
  EXPECT_NE(r.views[4].reason.find("outlier"), std::string::npos) << r.views[4].reason;
  EXPECT_FALSE(r.views.back().used);
  EXPECT_FALSE(r.views.back().found);
  for (size_t i = 0; i < r.views.size(); ++i)
    if (r.views[i].used) {
      EXPECT_LT(r.views[i].rms_px, 0.3) << r.views[i].name;
    }
  EXPECT_LT(r.rms_px, 0.2);
  Camera got = cam;
  got.K = r.K;
  const test::CameraErrors e = test::Compare(got, cam);
  EXPECT_LT(e.fx_pct, 0.5);
  EXPECT_LT(e.pp_px, 2.0);

  // Too few usable views: the error says how many there were.
  std::vector<BoardView> few(views.begin(), views.begin() + 4);
  try {
    CalibrateIntrinsics(few, b, {cam.width, cam.height});
    ADD_FAILURE() << "no error with 4 views";
  } catch (const CalibrateError& e) {
    EXPECT_NE(std::string(e.what()).find("only 4 usable"), std::string::npos) << e.what();
  }
}

TEST(WorldFrame, CameraBelowTheBeltOrUnsettledOrientationIsAnError) {
  const BoardSpec b{9, 6, 20};
  const Camera cam = Looking(0, b);
  const Detection det = DetectBoard(RenderBoard(cam, b, BoardPose{}), b);
  ASSERT_TRUE(det.found);
  const ExtrinsicResult ok = EstimateWorldFrame(det, b, cam.K, {0, 0, 0, 0, 0}, "cam");
  Camera got = cam;
  got.R = ok.R;
  got.t = ok.t;
  const test::CameraErrors e = test::Compare(got, cam);
  EXPECT_LT(e.centre_mm, 0.5);
  EXPECT_LT(e.rotation_deg, 0.05);
  EXPECT_LT(ok.rms_px, 0.2);

  Detection unsure = det;
  unsure.orientation_verified = false;
  EXPECT_THROW(EstimateWorldFrame(unsure, b, cam.K, {}, "cam"), CalibrateError);
  Detection mirrored = det;
  mirrored.corners = MirroredOrder(b, det.corners);  // as if seen from below
  EXPECT_THROW(EstimateWorldFrame(mirrored, b, cam.K, {}, "cam"), CalibrateError);
  EXPECT_THROW(EstimateWorldFrame(Detection{}, b, cam.K, {}, "cam"), CalibrateError);
}

TEST(Annotate, AxesStartAtTheOriginInTheirColours) {
  const BoardSpec b{9, 6, 20};
  const Camera cam = Looking(120, b);
  BoardRenderOptions opt;
  const cv::Mat img = RenderBoard(cam, b, BoardPose{}, opt);
  const Detection det = DetectBoard(img, b);
  const cv::Mat out = AnnotateWorldAxes(img, b, det, cam, 60);
  auto colour_at = [&](const cv::Vec3d& X) {
    cv::Point2d px;
    cam.ImgFromWorld(X, &px);
    return out.at<cv::Vec3b>(Camera::PixelOf(px));
  };
  const cv::Vec3b x = colour_at({30, 0, 0}), y = colour_at({0, 30, 0}), z = colour_at({0, 0, 30});
  EXPECT_GT(x[2], 200);
  EXPECT_LT(x[1], 60);
  EXPECT_GT(y[1], 150);
  EXPECT_LT(y[2], 60);
  EXPECT_GT(z[0], 200);
  EXPECT_LT(z[2], 60);
  EXPECT_EQ(AnnotateCorners(img, b, det).size(), img.size());
}

}  // namespace
}  // namespace mcv
