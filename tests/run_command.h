// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Running the project's scripts and tools from a test, as a user runs them.
#pragma once

#include <glib.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace mcv {
namespace test {

// The value of an environment variable, "" when unset.
inline std::string Env(const char* name) {
  const char* v = g_getenv(name);
  return v ? v : "";
}

// Runs a command (argv[0] searched on PATH); returns its stdout, sets
// *status to 0 when it exited with 0 (1 otherwise, -1 when it could not be
// started) and *err to its stderr.
inline std::string RunCommand(const std::vector<std::string>& argv, int* status,
                              std::string* err = nullptr) {
  std::vector<gchar*> args;
  for (const std::string& a : argv) args.push_back(const_cast<gchar*>(a.c_str()));
  args.push_back(nullptr);
  gchar *out = nullptr, *errs = nullptr;
  GError* error = nullptr;
  gint wait = 0;
  const gboolean ok = g_spawn_sync(nullptr, args.data(), nullptr, G_SPAWN_SEARCH_PATH, nullptr,
                                   nullptr, &out, &errs, &wait, &error);
  EXPECT_TRUE(ok) << (error ? error->message : "");
  std::string result = out ? out : "";
  if (err) *err = errs ? errs : "";
  *status = ok ? (g_spawn_check_wait_status(wait, nullptr) ? 0 : 1) : -1;
  g_free(out);
  g_free(errs);
  if (error) g_error_free(error);
  return result;
}

}  // namespace test
}  // namespace mcv
