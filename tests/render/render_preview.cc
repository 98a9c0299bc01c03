// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Renders the paper's ball (or a dumbbell / superquadric) from the five
// default cameras into PNGs, with timings: a visual check of the renderer.
//   render_preview OUTDIR [ball|dumbbell|superquadric|potato] [supersample] [noise] [blur]
#include "render/renderer.h"

#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: %s OUTDIR [ball|dumbbell|superquadric|potato] [ss] [noise] [blur]\n",
                 argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const std::string what = argc > 2 ? argv[2] : "ball";
  mcv::RenderOptions opt;
  opt.supersample = argc > 3 ? std::atoi(argv[3]) : 2;
  opt.noise_sigma = argc > 4 ? std::atof(argv[4]) : 1.5;
  opt.blur_sigma = argc > 5 ? std::atof(argv[5]) : 0.6;
  const cv::Vec3d c = mcv::DefaultRigCentre();
  mcv::Scene scene;
  scene.style = mcv::SceneStyle::kRealistic;
  const mcv::Pose pose = mcv::Pose::FromYawRollPitch(25, 0, 8, c + cv::Vec3d(0, 0, 22));
  if (what == "ball") scene.Add(mcv::PaperBall());
  else if (what == "dumbbell")
    scene.Add(mcv::MakeMesh(pose, mcv::MakeDumbbellMesh(45, 22, 10, 160, 160)));
  else if (what == "superquadric")
    scene.Add(mcv::MakeSuperquadric(pose, cv::Vec3d(35, 25, 22), 0.4, 0.7));
  else if (what == "potato")
    scene.Add(mcv::MakeMesh(mcv::Pose::FromYawRollPitch(0, 0, 0, c + cv::Vec3d(0, 0, 32)),
                            mcv::MakeBumpyMesh(32, 0.25, 6, 3)));
  const auto rig = mcv::DefaultRig();
  for (size_t i = 0; i < rig.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const cv::Mat img = mcv::RenderBGR(rig[i], scene, opt);
    const auto t1 = std::chrono::steady_clock::now();
    const cv::Mat mask = mcv::RenderMask(rig[i], scene);
    const auto t2 = std::chrono::steady_clock::now();
    std::printf("camera %zu (%s): image %.0f ms, mask %.0f ms, mask pixels %d\n", i,
                mcv::DefaultRigCameraName(static_cast<int>(i)),
                std::chrono::duration<double, std::milli>(t1 - t0).count(),
                std::chrono::duration<double, std::milli>(t2 - t1).count(), cv::countNonZero(mask));
    cv::imwrite(dir + "/" + what + "_cam" + std::to_string(i) + ".png", img);
    cv::imwrite(dir + "/" + what + "_mask" + std::to_string(i) + ".png", mask);
  }
  return 0;
}
