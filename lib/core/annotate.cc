// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/annotate.h"

#include <opencv2/imgproc.hpp>

#include <cstdio>

namespace mcv {

std::vector<cv::Rect> AnnotationTiles(int views, cv::Size size) {
  const int columns = 3;
  const int rows = (views + 1 + columns - 1) / columns;  // + one tile for the text
  const int w = size.width / columns, h = size.height / rows;
  std::vector<cv::Rect> tiles;
  for (int i = 0; i <= views; ++i) tiles.emplace_back((i % columns) * w, (i / columns) * h, w, h);
  return tiles;
}

namespace {

void DrawBox(const View& view, const Box& box, const cv::Rect& tile, const cv::Scalar& colour,
             cv::Mat& canvas) {
  if (box.Empty()) return;
  const double sx = double(tile.width) / view.mask.cols, sy = double(tile.height) / view.mask.rows;
  const double xs[2] = {box.x_l, box.x_u}, ys[2] = {box.y_l, box.y_u}, zs[2] = {box.z_l, box.z_u};
  cv::Point corner[8];
  for (int i = 0; i < 8; ++i) {
    cv::Point2d px;
    if (!view.camera.ImgFromWorld({xs[i & 1], ys[(i >> 1) & 1], zs[i >> 2]}, &px)) return;
    corner[i] = cv::Point(tile.x + cvRound(px.x * sx), tile.y + cvRound(px.y * sy));
  }
  for (int i = 0; i < 8; ++i)
    for (int bit = 0; bit < 3; ++bit) {
      const int j = i | (1 << bit);
      if (j == i) continue;
      cv::line(canvas, corner[i], corner[j], colour, 1, cv::LINE_AA);
    }
}

}  // namespace

void RenderAnnotation(const std::vector<View>& views, const std::vector<std::string>& names,
                      const std::vector<MeasurementRecord>& records, cv::Mat& canvas) {
  canvas.setTo(cv::Scalar(40, 40, 40, 255));
  const std::vector<cv::Rect> tiles = AnnotationTiles(static_cast<int>(views.size()),
                                                      canvas.size());
  const cv::Scalar green(80, 220, 80, 255), orange(0, 160, 255, 255), white(255, 255, 255, 255);
  for (size_t v = 0; v < views.size(); ++v) {
    const cv::Rect& tile = tiles[v];
    cv::Mat small, bgrx;
    cv::resize(views[v].mask, small, tile.size(), 0, 0, cv::INTER_AREA);
    cv::cvtColor(small, bgrx, cv::COLOR_GRAY2BGRA);
    bgrx.copyTo(canvas(tile));
    for (const MeasurementRecord& r : records)
      DrawBox(views[v], r.estimate.box, tile, r.complete ? green : orange, canvas);
    cv::rectangle(canvas, tile, cv::Scalar(90, 90, 90, 255), 1);
    const std::string name = v < names.size() ? names[v] : "view " + std::to_string(v);
    cv::putText(canvas, name, tile.tl() + cv::Point(6, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5, orange,
                1, cv::LINE_AA);
  }
  const cv::Rect text = tiles.back();
  int y = text.y + 22;
  if (records.empty())
    cv::putText(canvas, "no object", {text.x + 8, y}, cv::FONT_HERSHEY_SIMPLEX, 0.55, white, 1,
                cv::LINE_AA);
  for (const MeasurementRecord& r : records) {
    char line[128];
    std::snprintf(line, sizeof line, "%s%.2f +- %.2f cm3%s",
                  r.object_id >= 0 ? ("#" + std::to_string(r.object_id) + " ").c_str() : "",
                  r.volume_cm3(), r.stderr_cm3(), r.complete ? "" : "  (incomplete)");
    cv::putText(canvas, line, {text.x + 8, y}, cv::FONT_HERSHEY_SIMPLEX, 0.55,
                r.complete ? green : orange, 1, cv::LINE_AA);
    y += 22;
    if (y > text.y + text.height - 4) break;
  }
}

}  // namespace mcv
