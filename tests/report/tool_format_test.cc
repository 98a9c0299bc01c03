// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// tool::Format (tools/tool.h), which the report tools write every line of
// their Markdown with: a line is never cut, however long.
#include <gtest/gtest.h>

#include <string>

#include "tool.h"

namespace {

TEST(ToolFormat, KeepsLinesOfAnyLength) {
  const std::string word(3000, 'x');
  const std::string line = mcv::tool::Format("(%s; %d threads available).", word.c_str(), 2);
  EXPECT_EQ(line.size(), word.size() + 24);
  EXPECT_EQ(line, "(" + word + "; 2 threads available).");
}

TEST(ToolFormat, FormatsAsPrintfDoes) {
  EXPECT_EQ(mcv::tool::Format("%.2f cm^3 +- %.4f", 215.91547, 0.25811), "215.92 cm^3 +- 0.2581");
  EXPECT_EQ(mcv::tool::Format("%s", ""), "");
}

}  // namespace
