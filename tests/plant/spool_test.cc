// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// The plant spool (plant/spool.h): records come back in the order they were
// appended, across a reopen of the file; an acknowledged record is gone and
// its bytes with it; a record that does not fit is refused and nothing else
// is touched; a path that cannot hold a database is refused by name.
#include "plant/spool.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace mcv {
namespace plant {
namespace {

class SpoolTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/mcv-spool-test-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    path_ = dir_ + "/spool.sqlite";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_, path_;
};

TEST_F(SpoolTest, AppendsAndPeeksInOrder) {
  Spool s(path_, 0);
  EXPECT_EQ(s.Count(), 0u);
  std::int64_t last = 0;
  for (int i = 0; i < 10; ++i) {
    const std::int64_t seq = s.Append("{\"set\":" + std::to_string(i) + "}");
    EXPECT_GT(seq, last);
    last = seq;
  }
  EXPECT_EQ(s.Count(), 10u);
  const auto first = s.Peek(0, 4);
  ASSERT_EQ(first.size(), 4u);
  EXPECT_EQ(first[0].payload, "{\"set\":0}");
  EXPECT_EQ(first[3].payload, "{\"set\":3}");
  const auto rest = s.Peek(first.back().seq, 100);
  ASSERT_EQ(rest.size(), 6u);
  EXPECT_EQ(rest.front().payload, "{\"set\":4}");
  EXPECT_EQ(rest.back().payload, "{\"set\":9}");
  EXPECT_TRUE(s.Peek(last, 10).empty());
}

TEST_F(SpoolTest, BinaryPayloadKeptExactly) {
  Spool s(path_, 0);
  const std::string bytes("a\0b\n\xff", 5);
  s.Append(bytes);
  const auto r = s.Peek(0, 1);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].payload, bytes);
  EXPECT_EQ(s.Bytes(), 5u);
}

TEST_F(SpoolTest, RemoveAccountsBytesAndIgnoresRepeats) {
  Spool s(path_, 0);
  const auto a = s.Append("aaaa");
  const auto b = s.Append("bb");
  EXPECT_EQ(s.Bytes(), 6u);
  EXPECT_TRUE(s.Remove(a));
  EXPECT_FALSE(s.Remove(a));
  EXPECT_EQ(s.Count(), 1u);
  EXPECT_EQ(s.Bytes(), 2u);
  const auto r = s.Peek(0, 10);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].seq, b);
  // Removing out of order (QoS 1 acknowledgements may overtake) leaves the
  // others in order.
  const auto c = s.Append("c");
  const auto d = s.Append("d");
  EXPECT_TRUE(s.Remove(c));
  const auto left = s.Peek(0, 10);
  ASSERT_EQ(left.size(), 2u);
  EXPECT_EQ(left[0].seq, b);
  EXPECT_EQ(left[1].seq, d);
}

TEST_F(SpoolTest, SurvivesReopenWithNumbersNeverReused) {
  std::int64_t last = 0;
  {
    Spool s(path_, 0);
    s.Append("one");
    s.Append("two");
    last = s.Append("three");
    s.Remove(last);  // the highest number is gone, and must not come back
  }
  Spool s(path_, 0);
  EXPECT_EQ(s.Count(), 2u);
  EXPECT_EQ(s.Bytes(), 6u);
  const std::int64_t next = s.Append("four");
  EXPECT_GT(next, last);
  const auto r = s.Peek(0, 10);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].payload, "one");
  EXPECT_EQ(r[1].payload, "two");
  EXPECT_EQ(r[2].payload, "four");
}

TEST_F(SpoolTest, FullSpoolDropsTheNewest) {
  Spool s(path_, 10);
  EXPECT_GT(s.Append("12345"), 0);
  EXPECT_GT(s.Append("6789"), 0);
  EXPECT_EQ(s.Append("ab"), 0);  // 9 + 2 > 10: refused
  EXPECT_EQ(s.Count(), 2u);
  EXPECT_GT(s.Append("a"), 0);  // 10: fits exactly
  EXPECT_EQ(s.Append("b"), 0);
  EXPECT_EQ(s.Append(std::string(11, 'x')), 0);  // never fits
  const auto r = s.Peek(0, 10);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].payload, "12345");
  EXPECT_EQ(r[2].payload, "a");
  s.Remove(r[0].seq);
  EXPECT_GT(s.Append("ab"), 0);  // room again
}

TEST_F(SpoolTest, SmallerLimitOnReopenKeepsRecords) {
  {
    Spool s(path_, 0);
    s.Append("0123456789");
  }
  Spool s(path_, 4);
  EXPECT_EQ(s.Count(), 1u);
  EXPECT_EQ(s.Append("x"), 0);
  EXPECT_EQ(s.Peek(0, 1).at(0).payload, "0123456789");
}

TEST_F(SpoolTest, BadPathNamed) {
  const std::string bad = dir_ + "/no-such-folder/spool.sqlite";
  try {
    Spool s(bad, 0);
    FAIL() << "opened " << bad;
  } catch (const SpoolError& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

TEST_F(SpoolTest, NotADatabaseNamed) {
  {
    std::ofstream f(path_);
    f << "this is a text file, not an SQLite database, and it is long enough to have a header\n";
  }
  try {
    Spool s(path_, 0);
    FAIL() << "opened a text file as a spool";
  } catch (const SpoolError& e) {
    EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << e.what();
  }
}

TEST(RecordLabel, IdThenSetThenHead) {
  EXPECT_EQ(RecordLabel("{\"id\":\"lane1-17\",\"set\":17}"), "id \"lane1-17\"");
  EXPECT_EQ(RecordLabel("{\"set\":17,\"volume\":1.5}"), "set 17");
  EXPECT_EQ(RecordLabel("{\"set\": 3}"), "set 3");
  EXPECT_EQ(RecordLabel("{\"volume\":1.5}"), "record '{\"volume\":1.5}'");
  EXPECT_EQ(RecordLabel(std::string(50, 'x')), "record '" + std::string(40, 'x') + "...'");
}

}  // namespace
}  // namespace plant
}  // namespace mcv
