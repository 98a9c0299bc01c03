// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// Segmentation (segment/segmentation.h) on frames made of the input: its
// front picks the pixel format, size (up to 128x128, sometimes up to
// 256x256), row padding of every plane, YUV matrix and range, the
// segmenter's parameters, and a background (none, an image of the frame's
// size, an image of another size, or learned from the first frames); the
// rest is pixel data. Each plane is its own exact-size allocation, so a
// read past a row or a plane is caught by AddressSanitizer.
//
// Rules checked on every result: the mask is CV_8UC1 of the frame's size;
// without soft edges it holds only 0 and 255; area, bbox and touches_border
// describe the pixels >= 128; Segment(frame, &mask_out) into a padded
// buffer writes the same mask and nothing around it. A background of
// another size gives std::invalid_argument; nothing else may throw.
#include "core/measure.h"
#include "fuzz_input.h"
#include "fuzz_target.h"
#include "segment/segmentation.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <vector>

namespace {

using mcv::PixelFormat;
using mcv::fuzz::FuzzInput;

// Bytes per pixel of plane 0 for the packed formats (YUY2: 2 per pixel,
// by pairs).
int PackedBytes(PixelFormat f) {
  switch (f) {
    case PixelFormat::kGray8: return 1;
    case PixelFormat::kRGB:
    case PixelFormat::kBGR: return 3;
    case PixelFormat::kYUY2: return 2;
    case PixelFormat::kI420:
    case PixelFormat::kNV12: return 1;
    default: return 4;
  }
}

// A frame with its own planes.
struct Frame {
  mcv::ImageView view;
  std::vector<std::vector<uint8_t>> planes;
};

// Fills bytes from the input, then repeats what was taken (so short
// inputs still give texture, not zeros).
void Fill(FuzzInput* in, std::vector<uint8_t>* bytes) {
  const size_t take = std::min(bytes->size(), in->remaining());
  in->Bytes(bytes->data(), take);
  if (take == 0) return;
  for (size_t i = take; i < bytes->size(); ++i) (*bytes)[i] = (*bytes)[i % take];
}

Frame MakeFrame(FuzzInput* in, PixelFormat format, int w, int h, bool yuv_full, bool bt709) {
  Frame f;
  mcv::ImageView& v = f.view;
  v.format = format;
  v.width = w;
  v.height = h;
  v.yuv_matrix = bt709 ? mcv::YuvMatrix::kBT709 : mcv::YuvMatrix::kBT601;
  v.yuv_full_range = yuv_full;
  const int cw = (w + 1) / 2, ch = (h + 1) / 2;
  std::vector<std::pair<int, int>> rows;  // (row bytes, rows) per plane
  if (format == PixelFormat::kI420) {
    rows = {{w, h}, {cw, ch}, {cw, ch}};
  } else if (format == PixelFormat::kNV12) {
    rows = {{w, h}, {2 * cw, ch}};
  } else if (format == PixelFormat::kYUY2) {
    rows = {{4 * cw, h}};
  } else {
    rows = {{w * PackedBytes(format), h}};
  }
  f.planes.resize(rows.size());
  for (size_t p = 0; p < rows.size(); ++p) {
    const int pad_step = in->Int(0, 3), pad_steps = in->Int(0, 7);
    const int stride = rows[p].first + pad_step * pad_steps;
    f.planes[p].resize(static_cast<size_t>(stride) * rows[p].second);
    v.strides[p] = stride;
  }
  for (size_t p = 0; p < rows.size(); ++p) {
    Fill(in, &f.planes[p]);
    v.planes[p] = f.planes[p].data();
  }
  return f;
}

cv::Mat MakeBackground(FuzzInput* in, int w, int h) {
  cv::Mat bg(h, w, in->Bool() ? CV_8UC3 : CV_8UC1);
  std::vector<uint8_t> bytes(bg.total() * bg.elemSize());
  Fill(in, &bytes);
  std::memcpy(bg.data, bytes.data(), bytes.size());
  return bg;
}

void CheckResult(const mcv::SegmentResult& r, const mcv::ImageView& frame, bool soft) {
  MCV_FUZZ_CHECK(
      r.mask.type() == CV_8UC1 && r.mask.cols == frame.width && r.mask.rows == frame.height,
      "mask %dx%d type %d for a %dx%d frame", r.mask.cols, r.mask.rows, r.mask.type(), frame.width,
      frame.height);
  cv::Mat hard = r.mask >= 128;
  if (!soft) {
    const int other = cv::countNonZero((r.mask != 0) & (r.mask != 255));
    MCV_FUZZ_CHECK(other == 0, "%d pixels neither 0 nor 255 without soft edges", other);
  }
  const int area = cv::countNonZero(hard);
  MCV_FUZZ_CHECK(r.area == area, "area %d, mask has %d", r.area, area);
  cv::Rect bbox;
  if (area > 0) {
    std::vector<cv::Point> nz;
    cv::findNonZero(hard, nz);
    bbox = cv::boundingRect(nz);
  }
  MCV_FUZZ_CHECK(r.bbox == bbox, "bbox %d,%d %dx%d, mask's %d,%d %dx%d", r.bbox.x, r.bbox.y,
                 r.bbox.width, r.bbox.height, bbox.x, bbox.y, bbox.width, bbox.height);
  MCV_FUZZ_CHECK(r.touches_border == mcv::TouchesBorder(hard), "touches_border wrong");
  MCV_FUZZ_CHECK(std::isfinite(r.threshold) && std::isfinite(r.noise_sigma) &&
                     std::isfinite(r.weak_threshold) && std::isfinite(r.belt_gain),
                 "non-finite result fields");
}

}  // namespace

MCV_FUZZ_OPENCV_ONE_THREAD()

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzInput in(data, size);
  const PixelFormat format = static_cast<PixelFormat>(in.Int(0, 11));
  const bool big = in.Int(0, 7) == 0;
  const int w = in.Int(1, big ? 256 : 128), h = in.Int(1, big ? 256 : 128);
  const bool yuv_full = in.Bool(), bt709 = in.Bool();

  mcv::SegmentParams params;
  params.method = static_cast<mcv::ThresholdMethod>(in.Int(0, 2));
  params.threshold = in.Real(0, 255);
  params.blur = in.Int(0, 15);
  params.open = in.Int(0, 11);
  params.close = in.Int(0, 11);
  const uint8_t flags = in.Byte();
  params.keep_largest = flags & 1;
  params.fill_holes = flags & 2;
  params.invert = flags & 4;
  params.soft_edges = flags & 8;
  params.noise_factor = in.Real(0, 16);
  const int background = in.Int(0, 3);  // none, image, image of another size, learned
  const int frames = in.Int(1, 3);

  mcv::Segmenter segmenter(params);
  bool size_mismatch = false;
  if (background == 1) {
    segmenter.SetBackground(MakeBackground(&in, w, h));
  } else if (background == 2) {
    const int bw = in.Int(1, 64), bh = in.Int(1, 64);
    size_mismatch = bw != w || bh != h;
    segmenter.SetBackground(MakeBackground(&in, bw, bh));
  } else if (background == 3) {
    segmenter.LearnBackground(in.Int(1, 2));
  }

  try {
    for (int i = 0; i < frames; ++i) {
      Frame frame = MakeFrame(&in, format, w, h, yuv_full, bt709);
      const bool learning = segmenter.learning();
      mcv::SegmentResult r = segmenter.Segment(frame.view);
      MCV_FUZZ_CHECK(!size_mismatch, "a background of another size was accepted");
      CheckResult(r, frame.view, params.soft_edges && segmenter.has_background());
      if (FuzzVerbose())
        std::fprintf(stderr, "%s %dx%d%s: area %d, bbox %d,%d %dx%d, threshold %g\n",
                     mcv::PixelFormatName(format), w, h, learning ? " (learning)" : "", r.area,
                     r.bbox.x, r.bbox.y, r.bbox.width, r.bbox.height, r.threshold);
      if (learning) continue;
      // The same frame again into a padded buffer of the caller's: the same
      // mask, nothing written around it.
      const int pad = 3;
      cv::Mat outer(h + 2 * pad, w + 2 * pad, CV_8UC1, cv::Scalar(0x5a));
      cv::Mat inner = outer(cv::Rect(pad, pad, w, h));
      mcv::SegmentResult r2 = segmenter.Segment(frame.view, &inner);
      CheckResult(r2, frame.view, params.soft_edges && segmenter.has_background());
      MCV_FUZZ_CHECK(r2.mask.data == inner.data, "the result is not the caller's buffer");
      MCV_FUZZ_CHECK(cv::countNonZero(r.mask != inner) == 0,
                     "Segment(frame, &out) differs from Segment(frame)");
      cv::Mat border = outer.clone();
      border(cv::Rect(pad, pad, w, h)).setTo(0x5a);
      MCV_FUZZ_CHECK(cv::countNonZero(border != 0x5a) == 0, "pixels around mask_out were written");
    }
  } catch (const std::invalid_argument& e) {
    MCV_FUZZ_CHECK(size_mismatch, "invalid_argument for a frame of the background's size: %s",
                   e.what());
  } catch (const std::exception& e) {
    MCV_FUZZ_CHECK(false, "Segment threw: %s", e.what());
  }
  return 0;
}
