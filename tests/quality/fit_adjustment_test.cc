// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// mcv-fit-adjustment, run as a program: it recovers a known factor from
// synthetic measurements (matched by object-id, and by order), within the
// standard error it reports, reads records pretty-printed and in arrays as
// it reads JSON lines, prints a report a person reads, and rejects bad
// input with a message naming the file and line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

std::string g_tool;

std::string RunTool(const std::string& args, int* status) {
  const std::string cmd = g_tool + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int rc = pclose(p);
  *status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return out;
}

double Field(const std::string& json, const std::string& key) {
  const size_t k = json.find("\"" + key + "\":");
  if (k == std::string::npos) return NAN;
  return std::strtod(json.c_str() + k + key.size() + 3, nullptr);
}

std::string Dir() {
  const char* build = std::getenv("MCV_BUILD_ROOT");
  return std::string(build ? build : ".") + "/tests/quality";
}

// 20 reference objects of 50-300 cm^3 measured 5 % high with a 1 % scatter
// of the ratio: the factor is 1 / 1.05 and the tool must find it within 4 of
// its standard errors (about 0.2 %), in either matching mode.
TEST(FitAdjustment, RecoversAKnownFactor) {
  const double factor = 1 / 1.05;
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> size(50, 300);
  std::normal_distribution<double> scatter(0, 0.01);
  const std::string csv = Dir() + "/fit-refs.csv", jsonl = Dir() + "/fit-meas.jsonl",
                    ordered = Dir() + "/fit-meas-ordered.jsonl";
  std::vector<double> truth, measured;
  for (int i = 0; i < 20; ++i) {
    truth.push_back(size(rng));
    measured.push_back(truth.back() / factor * (1 + scatter(rng)));
  }
  {
    std::ofstream refs(csv), meas(jsonl), ord(ordered);
    refs << "id,true_volume_cm3\n";
    for (int i = 0; i < 20; ++i) {
      refs << (100 + i) << "," << truth[i] << "\n";
      ord << "{\"volume\":" << measured[i] << ",\"object-id\":null}\n";
    }
    // By id, in reverse order, with an adjustment already applied (the
    // tool must fit the raw volume).
    for (int i = 19; i >= 0; --i)
      meas << "{\"volume\":" << 0.9 * measured[i]
           << ",\"stderr\":0.1,\"raw-volume\":" << measured[i] << ",\"object-id\":" << (100 + i)
           << "}\n";
  }
  for (const std::string& file : {jsonl, ordered}) {
    int status;
    const std::string out = RunTool("--json --reference " + csv + " " + file, &status);
    ASSERT_EQ(status, 0) << out;
    const double a = Field(out, "adjustment"), se = Field(out, "stderr");
    std::printf("%s: adjustment %.5f +- %.5f (true %.5f)\n", file.c_str(), a, se, factor);
    EXPECT_GT(se, 0.0);
    EXPECT_LT(se, 0.005);
    EXPECT_NEAR(a, factor, 4 * se) << out;
    EXPECT_EQ(Field(out, "objects"), 20);
    EXPECT_NE(out.find("\"loo-rel-error\""), std::string::npos);
    // --value prints the number alone.
    const std::string value = RunTool("--value --reference " + csv + " " + file, &status);
    EXPECT_EQ(status, 0);
    EXPECT_NEAR(std::strtod(value.c_str(), nullptr), a, 1e-5);
  }
  int status;
  const std::string ls = RunTool("--method=ls --json --reference=" + csv + " " + ordered, &status);
  EXPECT_EQ(status, 0);
  EXPECT_NEAR(Field(ls, "adjustment"), factor, 4 * Field(ls, "stderr"));
}

// The same records pretty-printed over several lines (as `jq .` prints
// them), one after another and in an array, give the same fit as JSON
// lines; the report shows every object and the property to set.
TEST(FitAdjustment, PrettyPrintedRecordsAndTheReport) {
  const std::string csv = Dir() + "/fit-pretty.csv", lines = Dir() + "/fit-pretty-lines.jsonl",
                    pretty = Dir() + "/fit-pretty.json", array = Dir() + "/fit-pretty-array.json";
  const double truth[3] = {100, 200, 150}, measured[3] = {105.2, 211, 157.5};
  {
    std::ofstream refs(csv), one(lines), many(pretty), arr(array);
    refs << "id,true_volume_cm3\n";
    arr << "[\n";
    for (int i = 0; i < 3; ++i) {
      refs << "obj" << i << "," << truth[i] << "\n";
      one << "{\"volume\":" << measured[i] << ",\"object-id\":" << 7 + i << "}\n";
      many << "{\n  \"volume\": " << measured[i] << ",\n  \"note\": \"a {brace\\\" in\",\n"
           << "  \"object-id\": " << 7 + i << "\n}\n";
      arr << (i ? ",\n" : "") << "  {\n    \"volume\": " << measured[i]
          << ",\n    \"object-id\": " << 7 + i << "\n  }";
    }
    arr << "\n]\n";
  }
  // By id: the references are named 7, 8, 9 for these.
  std::ofstream(csv) << "id,true_volume_cm3\n7,100\n8,200\n9,150\n";
  int status;
  const std::string want = RunTool("--json --reference " + csv + " " + lines, &status);
  ASSERT_EQ(status, 0) << want;
  for (const std::string& file : {pretty, array}) {
    const std::string got = RunTool("--json --reference " + csv + " " + file, &status);
    EXPECT_EQ(status, 0) << got;
    EXPECT_EQ(got, want) << file;
  }
  // Concatenated and on standard input.
  const std::string piped = RunTool("--json --reference " + csv + " - < " + pretty, &status);
  EXPECT_EQ(piped, want);

  const std::string report = RunTool("--reference " + csv + " " + pretty, &status);
  ASSERT_EQ(status, 0) << report;
  const double a = Field(want, "adjustment");
  char line[64];
  std::snprintf(line, sizeof line, "adjustment=%.6g\n", a);
  EXPECT_NE(report.find(line), std::string::npos) << report;
  EXPECT_NE(report.find("3 reference objects, matched by object-id"), std::string::npos) << report;
  EXPECT_NE(report.find("measured cm3"), std::string::npos) << report;
  // One row per object: id, measured, true, ratio.
  for (int i = 0; i < 3; ++i) {
    std::snprintf(line, sizeof line, "%-6d %13.3f %13.3f %10.5f", 7 + i, measured[i], truth[i],
                  truth[i] / measured[i]);
    EXPECT_NE(report.find(line), std::string::npos) << line << "\n" << report;
  }
  std::snprintf(line, sizeof line, "adjustment %.6g +- ", a);
  EXPECT_NE(report.find(line), std::string::npos) << report;
  EXPECT_EQ(report.find('{'), std::string::npos) << report;
}

TEST(FitAdjustment, BadInputGivesAMessage) {
  int status;
  std::string out = RunTool("--reference /nonexistent.csv -", &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("/nonexistent.csv"), std::string::npos) << out;
  const std::string csv = Dir() + "/fit-bad.csv", jsonl = Dir() + "/fit-bad.jsonl";
  std::ofstream(csv) << "a,100\nb,200\nc,300\n";
  std::ofstream(jsonl) << "{\"volume\":105}\n{\"volume\":210}\n";
  out = RunTool("--reference " + csv + " " + jsonl, &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("2 measurements for 3 references"), std::string::npos) << out;
  // Broken JSON is named by file and line (of the stream, not of the record).
  std::ofstream(jsonl) << "{\"volume\":105}\nsome log line\n{\n  \"volume\": nul\n}\n";
  out = RunTool("--reference " + csv + " " + jsonl, &status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(out.find(jsonl + ":4: not JSON"), std::string::npos) << out;
  std::ofstream(jsonl) << "{\"volume\":\"105\"}\n";
  out = RunTool("--reference " + csv + " " + jsonl, &status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(out.find(jsonl + ":1: \"volume\" is not a number"), std::string::npos) << out;
  // Options: unknown, bad value, --json with --value.
  out = RunTool("--frobnicate --reference " + csv, &status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(out.find("--frobnicate"), std::string::npos) << out;
  out = RunTool("--method=median --reference " + csv, &status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(out.find("--method 'median'"), std::string::npos) << out;
  out = RunTool("--json --value --reference " + csv, &status);
  EXPECT_EQ(status, 2);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PATH/TO/mcv-fit-adjustment\n", argv[0]);
    return 2;
  }
  g_tool = argv[1];
  return RUN_ALL_TESTS();
}
