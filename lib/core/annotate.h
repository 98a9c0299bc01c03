// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The operator's picture of a measurement: every view's silhouette tiled,
// each with the measured box drawn in it, and the records as text.
#pragma once

#include "core/record.h"
#include "core/view.h"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace mcv {

// Tiles for n views on a canvas of `size`: three columns, as many rows as
// needed, the last tile (or a band) for the text.
std::vector<cv::Rect> AnnotationTiles(int views, cv::Size size);

// Draws into `canvas` (CV_8UC4, BGRx): the masks scaled into their tiles,
// each record's box projected into every view (green when complete, orange
// otherwise), view names, and one line of text per record.
void RenderAnnotation(const std::vector<View>& views, const std::vector<std::string>& names,
                      const std::vector<MeasurementRecord>& records, cv::Mat& canvas);

}  // namespace mcv
