/* SPDX-License-Identifier: LGPL-2.1-or-later
 * Copyright (C) 2026 gst-mcvolume developers */
/* An OpenCV image as a video buffer, for the sources that render. */
#pragma once

#include <gst/gst.h>
#include <gst/video/video.h>

#include <opencv2/core.hpp>

/* A new buffer of the format `info` describes (GRAY8, BGR, RGB, BGRx or
 * I420) holding `img`, an 8-bit BGR or single-channel image of info's size;
 * I420 goes through GStreamer's converter, so the colorimetry is the caps'.
 * NULL when the buffer cannot be mapped or converted. */
GstBuffer *mcv_buffer_from_mat (const cv::Mat & img, const GstVideoInfo * info);
