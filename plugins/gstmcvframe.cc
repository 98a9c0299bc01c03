// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
/* gst-mcvolume
 *
 * An OpenCV image as a video buffer (gstmcvframe.h).
 */

#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include "gstmcvframe.h"

#include <opencv2/imgproc.hpp>

/* Writes the rendered image (BGR or GRAY8) into a mapped frame of a packed
 * format, honouring the frame's stride. */
static void
write_packed (const cv::Mat & img, GstVideoFrame * frame)
{
  const int w = GST_VIDEO_FRAME_WIDTH (frame), h = GST_VIDEO_FRAME_HEIGHT (frame);
  const bool gray = img.channels () == 1;
  void *data = GST_VIDEO_FRAME_PLANE_DATA (frame, 0);
  const size_t stride = GST_VIDEO_FRAME_PLANE_STRIDE (frame, 0);
  switch (GST_VIDEO_FRAME_FORMAT (frame)) {
    case GST_VIDEO_FORMAT_GRAY8:{
      cv::Mat out (h, w, CV_8UC1, data, stride);
      if (gray)
        img.copyTo (out);
      else
        cv::cvtColor (img, out, cv::COLOR_BGR2GRAY);
      break;
    }
    case GST_VIDEO_FORMAT_BGR:{
      cv::Mat out (h, w, CV_8UC3, data, stride);
      if (gray)
        cv::cvtColor (img, out, cv::COLOR_GRAY2BGR);
      else
        img.copyTo (out);
      break;
    }
    case GST_VIDEO_FORMAT_RGB:{
      cv::Mat out (h, w, CV_8UC3, data, stride);
      cv::cvtColor (img, out, gray ? cv::COLOR_GRAY2RGB : cv::COLOR_BGR2RGB);
      break;
    }
    case GST_VIDEO_FORMAT_BGRx:
    default:{
      cv::Mat out (h, w, CV_8UC4, data, stride);
      cv::cvtColor (img, out, gray ? cv::COLOR_GRAY2BGRA : cv::COLOR_BGR2BGRA);
      break;
    }
  }
}

GstBuffer *
mcv_buffer_from_mat (const cv::Mat & img, const GstVideoInfo * info)
{
  GstBuffer *buf = gst_buffer_new_allocate (NULL, GST_VIDEO_INFO_SIZE (info), NULL);
  GstVideoFrame frame;
  if (!gst_video_frame_map (&frame, info, buf, GST_MAP_WRITE)) {
    gst_buffer_unref (buf);
    return NULL;
  }
  if (GST_VIDEO_INFO_FORMAT (info) == GST_VIDEO_FORMAT_I420) {
    /* Planar YUV: let GStreamer's converter apply the colorimetry. */
    GstVideoInfo bgr_info;
    gst_video_info_set_format (&bgr_info, GST_VIDEO_FORMAT_BGR, GST_VIDEO_INFO_WIDTH (info),
        GST_VIDEO_INFO_HEIGHT (info));
    GST_VIDEO_INFO_FPS_N (&bgr_info) = GST_VIDEO_INFO_FPS_N (info);
    GST_VIDEO_INFO_FPS_D (&bgr_info) = GST_VIDEO_INFO_FPS_D (info);
    GST_VIDEO_INFO_PAR_N (&bgr_info) = GST_VIDEO_INFO_PAR_N (info);
    GST_VIDEO_INFO_PAR_D (&bgr_info) = GST_VIDEO_INFO_PAR_D (info);
    GstBuffer *bgr = gst_buffer_new_allocate (NULL, GST_VIDEO_INFO_SIZE (&bgr_info), NULL);
    GstVideoFrame bgr_frame;
    gst_video_frame_map (&bgr_frame, &bgr_info, bgr, GST_MAP_WRITE);
    write_packed (img, &bgr_frame);
    GstVideoConverter *conv = gst_video_converter_new (&bgr_info, (GstVideoInfo *) info, NULL);
    if (conv) {
      gst_video_converter_frame (conv, &bgr_frame, &frame);
      gst_video_converter_free (conv);
    }
    gst_video_frame_unmap (&bgr_frame);
    gst_buffer_unref (bgr);
    if (!conv) {
      gst_video_frame_unmap (&frame);
      gst_buffer_unref (buf);
      return NULL;
    }
  } else {
    write_packed (img, &frame);
  }
  gst_video_frame_unmap (&frame);
  return buf;
}
