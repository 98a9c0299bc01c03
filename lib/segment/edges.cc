// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "segment/edges.h"

#include "core/mask_extent.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdint>

namespace mcv {

namespace {

// What the half-coverage rule and the soft edges both read, within the
// silhouettes' bounding box grown by `margin` windows:
//   - the local object level of each cue: the largest evidence of a mask
//     pixel within a window;
//   - the interior: pixels a whole window inside the outline, whatever
//     their level.
// Row r of the region: the mask, the interior, each cue's evidence (e) and
// local level (l); the chroma pointers are null without chroma.
struct EdgeRow {
  uint8_t* m;
  const uint8_t* inside;
  const float *el, *ll, *ec, *lc;
};

struct EdgeLevels {
  cv::Rect roi;
  cv::Mat m_roi;                     // the mask inside roi (a view, not a copy)
  cv::Mat level_luma, level_chroma;  // level_chroma empty without chroma
  cv::Mat interior;

  EdgeRow Row(int r, const cv::Mat& e_luma, const cv::Mat& e_chroma) {
    const bool chroma = !e_chroma.empty();
    return {m_roi.ptr<uint8_t>(r),
            interior.ptr<uint8_t>(r),
            e_luma.ptr<float>(roi.y + r) + roi.x,
            level_luma.ptr<float>(r),
            chroma ? e_chroma.ptr<float>(roi.y + r) + roi.x : nullptr,
            chroma ? level_chroma.ptr<float>(r) : nullptr};
  }
};

// A roi-sized image of `type` in the memory of *store (grown to `full`
// once, then reused: no allocation per frame). A header of its own, not a
// submatrix, so OpenCV's filters see its edge as the image's edge.
cv::Mat Scratch(cv::Mat* store, cv::Size full, cv::Size roi, int type) {
  if (store->type() != type || store->cols < roi.width || store->rows < roi.height)
    store->create(std::max(full.height, roi.height), std::max(full.width, roi.width), type);
  return cv::Mat(roi.height, roi.width, type, store->data, store->step[0]);
}

// `work` holds the images' memory between frames (masked level, the two
// levels, the interior).
bool MakeEdgeLevels(const cv::Mat& e_luma, const cv::Mat& e_chroma, int window, int margin,
                    cv::Mat* mask, EdgeLevels* out, EdgeWork* work) {
  cv::Rect roi = MaskBoundingRect(*mask);
  if (roi.empty()) return false;
  roi -= cv::Point(margin * window, margin * window);
  roi += cv::Size(2 * margin * window, 2 * margin * window);
  roi &= cv::Rect(0, 0, mask->cols, mask->rows);
  out->roi = roi;
  out->m_roi = (*mask)(roi);
  const cv::Size full = mask->size();
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(window, window));
  auto local_level = [&](const cv::Mat& e, cv::Mat* store) {
    cv::Mat masked = Scratch(&(*work)[0], full, roi.size(), CV_32F);
    masked.setTo(0);
    e(roi).copyTo(masked, out->m_roi);
    cv::Mat level = Scratch(store, full, roi.size(), CV_32F);
    cv::dilate(masked, level, kernel);
    return level;
  };
  out->level_luma = local_level(e_luma, &(*work)[1]);
  out->level_chroma = e_chroma.empty() ? cv::Mat() : local_level(e_chroma, &(*work)[2]);
  out->interior = Scratch(&(*work)[3], full, roi.size(), CV_8UC1);
  cv::erode(out->m_roi, out->interior,
            cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * window + 1, 2 * window + 1)),
            cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  return true;
}

// The common frame of the two rules: the levels of the silhouettes'
// surroundings (`margin` windows around them), then pixel(row, c) for every
// pixel of that region, row by row.
template <typename Fn>
void ForEdgeRegion(const cv::Mat& e_luma, const cv::Mat& e_chroma, int blur, int margin,
                   cv::Mat* mask, EdgeWork* work, Fn pixel) {
  const int window = std::max(3, OddKernel(blur));
  EdgeLevels lv;
  if (!MakeEdgeLevels(e_luma, e_chroma, window, margin, mask, &lv, work)) return;
  for (int r = 0; r < lv.roi.height; ++r) {
    const EdgeRow row = lv.Row(r, e_luma, e_chroma);
    for (int c = 0; c < lv.roi.width; ++c) pixel(row, c);
  }
}

}  // namespace

int OddKernel(int size) {
  if (size <= 1) return 0;
  return size % 2 == 1 ? size : size + 1;
}

void HalfCoverageEdges(const cv::Mat& e_luma, const cv::Mat& e_chroma, double weak, int blur,
                       cv::Mat* mask, EdgeWork* work) {
  // Only the silhouettes' surroundings matter: work in their bounding box.
  // Partial coverage exists only along the outline: pixels more than a
  // window inside it are kept whatever their level (a dark part next to a
  // bright one is not an edge). The band is a whole window deep because a
  // blurred, upsampled chroma edge can spread that far outwards.
  const float w = static_cast<float>(weak);
  ForEdgeRegion(e_luma, e_chroma, blur, 1, mask, work, [w](const EdgeRow& row, int c) {
    if (!row.m[c] || row.inside[c]) return;
    const bool by_luma = row.ll[c] > w && row.el[c] >= 0.5f * row.ll[c];
    const bool by_chroma = row.ec && row.lc[c] > w && row.ec[c] >= 0.5f * row.lc[c];
    if (!by_luma && !by_chroma) row.m[c] = 0;
  });
}

void SoftEdges(const cv::Mat& e_luma, const cv::Mat& e_chroma, double weak, int blur, cv::Mat* mask,
               EdgeWork* work) {
  const float w = static_cast<float>(weak);
  ForEdgeRegion(e_luma, e_chroma, blur, 2, mask, work, [w](const EdgeRow& row, int c) {
    if (row.inside[c]) return;
    float fraction = 0;
    if (row.ll[c] > w) fraction = row.el[c] / row.ll[c];
    if (row.ec && row.lc[c] > w) fraction = std::max(fraction, row.ec[c] / row.lc[c]);
    const float v = std::clamp(fraction, 0.0f, 1.0f) * 255.0f;
    // Keep the hard verdict: object pixels >= 128, belt pixels <= 127.
    row.m[c] = row.m[c] ? static_cast<uint8_t>(std::clamp(v + 0.5f, 128.0f, 255.0f))
                        : static_cast<uint8_t>(std::clamp(v + 0.5f, 0.0f, 127.0f));
  });
}

}  // namespace mcv
