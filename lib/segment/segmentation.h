// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Silhouette segmentation (paper section 4, and beyond it): the pipeline
// that composes the units of lib/segment.
//   - Without a background: grey from any input (formats.h), denoise,
//     automatic threshold (threshold.h), morphological opening then closing
//     (core/mask.h).
//   - With an empty-belt reference: a background difference, shadow-aware
//     and using chroma where the object is coloured and the belt is
//     neutral; hysteresis (hysteresis.h) and the half-coverage edge or the
//     soft edges (edges.h) along the outline.
// Callers need only this header: it includes the frame formats, the
// thresholds and the mask operations.
#pragma once

#include "core/mask.h"
#include "segment/edges.h"
#include "segment/formats.h"
#include "segment/hysteresis.h"
#include "segment/threshold.h"

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace mcv {

struct SegmentParams {
  ThresholdMethod method = ThresholdMethod::kIterative;
  double threshold = 128;  // grey level for kFixed (on the difference image with a background)
  int blur = 5;            // Gaussian kernel size in px, 0 = off (odd; even sizes round up)
  int open = 5;            // elliptical opening kernel size, 0 = off
  int close = 5;           // elliptical closing kernel size, 0 = off
  bool keep_largest = false;
  bool fill_holes = false;
  bool invert = false;  // object darker than the background (grey threshold, or the
                        // luma difference of GRAY8 frames; no effect on colour frames
                        // with a background)
  // With a background: the weak (hysteresis) level in multiples of the
  // measured noise of the difference; pixels above it join the silhouette
  // when connected to pixels above the automatic threshold.
  double noise_factor = 4.0;
  // With a background: the mask carries each pixel's object coverage along
  // the outline instead of 0/255 there (see SegmentResult::mask).
  bool soft_edges = false;
  // With a background: thresholds and edges that follow the frame's own
  // noise (see docs/SEGMENTATION.md, "Noise-aware mode"). Off by default.
  bool noise_aware = false;
};

struct SegmentResult {
  // CV_8UC1, frame size: 0 or 255.
  // With soft_edges (and a background) the pixels along the outline carry
  // the object's coverage instead, 0..255, from the anti-aliased edge (the
  // pixel's evidence as a fraction of the object's next to it). Exactly
  // the hard mask's pixels are >= 128: thresholding at 128 gives the hard
  // mask back. area, bbox and touches_border describe the hard mask.
  cv::Mat mask;
  int area = 0;                 // foreground pixels
  cv::Rect bbox;                // bounding rectangle of the foreground (empty when area = 0)
  double threshold = 0;         // the threshold used (grey, or difference level)
  bool touches_border = false;  // foreground reaches the outermost row or column
  // With a background: the measured noise (std, grey levels) of the luma
  // difference and the weak level used; 0 without a background.
  double noise_sigma = 0;
  double weak_threshold = 0;
  // With a background: the belt's brightness relative to the reference
  // (median ratio; 1 = unchanged), compensated before the difference.
  double belt_gain = 1;
  // With a background: the part of the frame segmented at full resolution
  // (where it differs from the reference, padded; the whole frame when most
  // of it differs); empty when nothing differs. The rest is belt.
  cv::Rect work_region;
};

// Segments frames of one camera.
//
// Without a background it is the paper's pipeline on grey: blur, the
// automatic (or fixed) threshold, opening then closing, then optionally the
// largest component and filled holes.
//
// With a background (set from an image, or learned from the first frames
// while the belt is empty) the threshold applies to a shadow-aware colour
// difference against it. The reference is first scaled by the belt's
// measured gain (exposure or lamp drift); then, per pixel, two cues:
//   - brightness: the luma increase over the belt (a shadow never
//     brightens);
//   - chroma: the chroma left after removing a pure darkening of the belt's
//     colour (a shadow scales the belt's colour, it does not change its
//     hue), in noise-equivalent luma levels.
// The difference level is the larger of the two. Then:
//   1. the automatic threshold on its histogram picks confident object
//      pixels;
//   2. pixels above a weak level (noise_factor times the measured noise)
//      that connect to them are added (hysteresis);
//   3. each boundary pixel is kept when its evidence reaches half the local
//      object level (half-coverage edge);
//   4. opening, closing and the options, as without a background;
//   5. with soft_edges, each outline pixel's coverage (SegmentResult::mask).
// Grey-only frames (GRAY8) have no chroma, and a darkening cannot be told
// from a shadow there: only brightening counts (with `invert`, only
// darkening, shadows included).
class Segmenter {
 public:
  explicit Segmenter(const SegmentParams& params = SegmentParams());

  const SegmentParams& params() const { return params_; }
  void set_params(const SegmentParams& params) { params_ = params; }

  // Sets the empty-belt reference (BGR or grey, any size equal to the frames').
  void SetBackground(const cv::Mat& background_bgr);
  // Loads the reference from an image file; throws std::runtime_error naming
  // the file when it cannot be read.
  void LoadBackground(const std::string& path);
  // Starts learning the background from the next `frames` frames passed to
  // Segment(), which return empty masks meanwhile.
  void LearnBackground(int frames);
  bool has_background() const { return !background_image_.empty() || learned_.valid(); }
  bool learning() const { return learn_remaining_ > 0; }
  // Size of the reference (empty when there is none yet).
  cv::Size background_size() const {
    return learned_.valid() ? learned_.y.size() : background_image_.size();
  }
  void ClearBackground();

  // Segments one frame into a new mask. Throws std::invalid_argument for
  // an empty frame, or one that does not match the background (its size,
  // or the layout it was learned from).
  SegmentResult Segment(const ImageView& frame);
  // The same, writing the mask into `mask_out`: a CV_8UC1 image of the
  // frame's size, typically a header onto an output buffer with its own
  // stride (rows may be padded).
  //   - Every pixel of it is written (the same values Segment(frame)
  //     returns); nothing around it is read or written.
  //   - result.mask is a header onto its pixels, so the caller needs no
  //     copy.
  // Throws std::invalid_argument as Segment(frame) does, and when mask_out
  // is null, not CV_8UC1 or not the frame's size.
  SegmentResult Segment(const ImageView& frame, cv::Mat* mask_out);

  // Normalised planes of a frame (YCbCrPlanes, formats.h): full-range luma
  // (CV_32F, frame size) and centred full-range chroma Cb, Cr (CV_32F, at
  // the format's chroma resolution; empty for GRAY8). Public for tests and
  // tools.
  using Planes = YCbCrPlanes;
  static Planes PlanesFromImage(const ImageView& frame);

 private:
  // Background planes for frames like `frame` (same chroma layout/matrix).
  const Planes& BackgroundFor(const ImageView& frame);
  // The part of a frame that differs from the reference, found on a sparse
  // grid (the full-resolution work then runs only there); also the belt's
  // gain. kNone: nothing changed; kWhole: the grid is too coarse for the frame.
  enum class ChangeResult { kNone, kRegion, kWhole };
  ChangeResult FindChange(const ImageView& frame, float* gain, cv::Rect* core);
  // The paths write the mask into *out (CV_8UC1, frame size; allocated by
  // Segment(frame), the caller's with Segment(frame, mask_out)).
  SegmentResult SegmentRegion(const ImageView& frame, const Planes& bg, int chroma_layout,
                              const cv::Rect& crop, const cv::Rect& core, float gain, cv::Mat* out);
  SegmentResult SegmentGrey(const ImageView& frame, cv::Mat* out);
  SegmentResult SegmentDifference(const ImageView& frame, cv::Mat* out);
  void SampleReference(const Planes& p, int chroma_layout);
  bool NoiseAwareDecision(const cv::Rect& core, double measured_sigma, double weak, double strong);
  SegmentResult SegmentInto(const ImageView& frame, cv::Mat* out);

  SegmentParams params_;
  cv::Mat background_image_;  // reference image as given (BGR or grey)
  Planes learned_;            // or: reference learned from frames (frame space)
  int learned_key_ = -1;
  Planes cached_;  // background in the current frames' space, blurred
  int cached_key_ = -1;
  int cached_blur_ = -1;
  Planes learn_sum_;
  int learn_total_ = 0;
  // Working images, kept between frames so a stream does not allocate (and
  // page-fault) megabytes per frame.
  Planes work_;
  cv::Mat cached_y_small_;  // reference luma at chroma resolution
  cv::Mat y_small_, chroma_small_, e_luma_, e_chroma_, evidence_;
  std::vector<float> ratios_;
  std::vector<float> residual_;  // one row of the chroma residual (Cb then Cr)
  cv::Mat grid_, changed_;       // FindChange's samples
  cv::Mat grid_bg_;              // the unblurred reference at those samples (Y, Cb, Cr)
  cv::Mat smooth_;               // the grey path's blurred frame
  std::vector<uint16_t> blur_rows_;
  cv::Mat region_mask_;                 // the mask inside the crop, before it goes out
  cv::Mat smooth_evidence_, decision_;  // noise-aware mode: the denoised evidence, the decision
  std::vector<float> samples_;          // its belt samples
  EdgeWork edge_work_;                  // the edge rules' levels and interior
  HysteresisBuffers hysteresis_;
  int learn_remaining_ = 0;
};

}  // namespace mcv
