// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Camera frames as the segmenter (segmentation.h) reads them: the raw
// video layouts, a borrowed view of a frame's planes, and the colour
// conversions to its grey image and to its normalised luma and chroma
// planes.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <string>

namespace mcv {

// Raw video layouts the segmenter reads directly (names as GStreamer's).
enum class PixelFormat {
  kGray8,
  kRGB,
  kBGR,
  kRGBx,
  kBGRx,
  kxRGB,
  kxBGR,
  kRGBA,
  kBGRA,
  kI420,
  kNV12,
  kYUY2,
};

// Parses "GRAY8", "BGRx", "I420", ... ; returns false on an unknown name.
bool PixelFormatFromString(const std::string& name, PixelFormat* format);
// The GStreamer name of a format ("GRAY8", "BGRx", ...).
const char* PixelFormatName(PixelFormat format);
// True for I420, NV12 and YUY2 (luma plane plus subsampled chroma).
bool IsYuv(PixelFormat format);

// The YCbCr matrix of a YUV frame (RGB frames are converted with BT.601).
enum class YuvMatrix { kBT601, kBT709 };

// A borrowed frame: plane pointers and strides as the buffer has them (rows
// may be padded). Planes unused by the format are null.
//   GRAY8, packed RGB/BGR (3 bytes), RGBx/BGRx/xRGB/xBGR/RGBA/BGRA (4 bytes),
//   YUY2 (Y0 U Y1 V per pixel pair): plane 0 only.
//   I420: Y, U, V planes (chroma ceil(w/2) x ceil(h/2)).
//   NV12: Y plane, interleaved UV plane (ceil(w/2) pairs x ceil(h/2)).
struct ImageView {
  PixelFormat format = PixelFormat::kGray8;
  int width = 0;
  int height = 0;
  std::array<const uint8_t*, 3> planes = {nullptr, nullptr, nullptr};
  std::array<int, 3> strides = {0, 0, 0};
  // YUV frames only: matrix and range of the samples (limited = Y 16..235,
  // chroma 16..240, as most cameras and encoders deliver).
  YuvMatrix yuv_matrix = YuvMatrix::kBT601;
  bool yuv_full_range = false;

  // Views over a continuous cv::Mat (CV_8UC1 grey, CV_8UC3 BGR, CV_8UC4 BGRx).
  static ImageView FromMat(const cv::Mat& image);
};

// Throws std::invalid_argument ("segmentation: empty frame") when the frame
// has no pixels.
void CheckFrame(const ImageView& frame);

// Grey image of a frame: for GRAY8, I420 and NV12 the Y plane itself (a
// borrowed view, no copy, no conversion); for YUY2 the Y samples extracted
// into a new image; for RGB-like formats the luma (ITU-R BT.601 weights).
cv::Mat GreyFromImage(const ImageView& frame);

// Byte positions of R, G, B inside one pixel of an RGB-like format, and the
// pixel size in bytes (all 0 for GRAY8 and the YUV formats).
struct RgbLayout {
  int channels;
  int r, g, b;
};
RgbLayout RgbLayoutOf(PixelFormat format);

// Luma/chroma weights of a YCbCr matrix: Y = kr R + (1 - kr - kb) G + kb B,
// Cb = (B - Y) / (2 (1 - kb)), Cr = (R - Y) / (2 (1 - kr)).
struct LumaWeights {
  double kr, kb;
};
LumaWeights WeightsOf(YuvMatrix matrix);

// How a format carries chroma: none (GRAY8), one sample per pixel (RGB),
// 2x2 subsampled (I420, NV12), 2x1 subsampled (YUY2).
enum class ChromaLayout { kNone = 0, kFull = 1, k420 = 2, k422 = 3 };
ChromaLayout ChromaLayoutOf(PixelFormat format);
// The size of the chroma planes of a width x height frame ({0, 0} for kNone).
cv::Size ChromaSize(ChromaLayout layout, int width, int height);

// Full-resolution Y, Cb, Cr (CV_32F, full range, chroma centred on 0) of
// BGR/RGB-like 8-bit pixels (`pixels` of layout.channels channels), with
// the given matrix.
void YCbCrFromRgb(const cv::Mat& pixels, const RgbLayout& layout, YuvMatrix matrix, cv::Mat* y,
                  cv::Mat* cb, cv::Mat* cr);

// Normalised planes of a frame: full-range luma (CV_32F, frame size) and
// centred full-range chroma Cb, Cr (CV_32F, at the format's chroma
// resolution; empty for GRAY8). YUV samples are scaled from their range
// (limited or full) to full range; RGB-like pixels are converted with
// BT.601.
struct YCbCrPlanes {
  cv::Mat y, cb, cr;
  bool valid() const { return !y.empty(); }
  bool has_chroma() const { return !cb.empty(); }
};

// Fills `planes` with the normalised planes of `frame` in one pass over the
// samples, reusing their memory where the sizes allow. Throws
// std::invalid_argument for an empty frame or a plane the format needs
// that is missing.
void YCbCrPlanesInto(const ImageView& frame, YCbCrPlanes* planes);

}  // namespace mcv
