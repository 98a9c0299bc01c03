// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// For a gtest program that drives elements: GStreamer is initialised once,
// before the first test, and a GLib critical (a failed precondition in
// GStreamer) or error fails the test. Including this header registers it.
#pragma once

#include <glib.h>
#include <gst/gst.h>
#include <gtest/gtest.h>

namespace mcv::test {

class GstEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    gst_init(nullptr, nullptr);
    g_log_set_always_fatal(static_cast<GLogLevelFlags>(G_LOG_LEVEL_CRITICAL | G_LOG_LEVEL_ERROR));
  }
};
inline ::testing::Environment* const kGstEnvironment = ::testing::AddGlobalTestEnvironment(
    new GstEnvironment);

}  // namespace mcv::test
