// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// mcv-fit-adjustment: the adjustment factor of a product class from
// measurements of reference objects of known volume.
//
//   mcv-fit-adjustment --reference refs.csv [--method ratio|ls]
//                      [--json | --value] [measurements.jsonl ...]
//
// refs.csv: lines "id,true_volume_cm3" (a header line and # comments are
// skipped). The measurements are mcvolume's JSON records (one a line, or
// pretty-printed, or in arrays: fit_input.h); each is matched to a
// reference by its "object-id", or, when no record has one, by order (the
// i-th measurement is the i-th reference). The fit uses "raw-volume" (before
// any adjustment already applied), else "volume".
//
// The default estimator is the mean ratio a = mean(t_i / m_i) with standard
// error sd(t/m) / sqrt(n): a visual hull's excess is a fraction of the
// object's volume set by its shape, not a fixed amount, so the ratios of one
// class scatter alike whatever the size and each object counts once. The
// least-squares factor through the origin, a = sum(t m) / sum(m^2)
// (--method ls), weights objects by m^2, i.e. is right for an additive error;
// both are printed. Output: a report (every object's measured and true
// volume, their ratio, the adjusted volume and its error, also with the
// object left out of the fit; the factor with its standard error, the
// prediction error for one new object, and the property to set); --json
// prints the same as one JSON object; --value prints the number alone, for
// `mcvolume adjustment=$(mcv-fit-adjustment --value ...)`.
#include "fit_input.h"
#include "tool.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using mcv::tool::UsageError;

// Input that cannot be fitted: exit status 2, as a usage error without the
// pointer to --help.
[[noreturn]] void Fail(const std::string& what) { throw mcv::tool::NotFoundError(what); }

struct Pair {
  std::string id;
  double truth, measured;
};

// Mean ratio or least-squares factor of the pairs, leaving out `skip`.
double Fit(const std::vector<Pair>& pairs, bool ls, size_t skip = SIZE_MAX) {
  double a = 0, b = 0;
  size_t n = 0;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (i == skip) continue;
    if (ls) {
      a += pairs[i].truth * pairs[i].measured;
      b += pairs[i].measured * pairs[i].measured;
    } else {
      a += pairs[i].truth / pairs[i].measured;
      b += 1;
    }
    ++n;
  }
  return n ? a / b : NAN;
}

struct Options {
  std::string reference, method = "ratio";
  bool value_only = false;
  bool json = false;
  std::vector<std::string> inputs;  // "-": standard input
};

Options ParseArgs(int argc, char** argv) {
  Options opt;
  mcv::tool::Options cli(
      "mcv-fit-adjustment",
      {"--reference refs.csv [--method ratio|ls] [--json | --value] [MEASUREMENTS.jsonl...]"},
      "Fits the adjustment factor of a product class (mcvolume's `adjustment`) from measurements "
      "of\nreference objects of known volume, and shows how well it fits each of them, also "
      "left out of the fit.",
      "Reads the references, refs.csv: lines \"id,true_volume_cm3\" (a header line and # "
      "comments are\nskipped), and the measurements: mcvolume's JSON records from the files "
      "given, or standard input\nwithout any (or \"-\"), one record a line, pretty-printed "
      "(jq .), several one after another or in\nJSON arrays; other lines of a log are skipped. "
      "A record is matched to its reference by \"object-id\",\nor, when no record has one, "
      "by order. The fit uses \"raw-volume\" (before any adjustment already\napplied), else "
      "\"volume\".\n\nPrints a report on stdout: per object the measured and true volume, "
      "their ratio, the adjusted\nvolume and its error, and its error when left out of the "
      "fit; then the factor with its standard\nerror, the other method's factor, the expected "
      "error of one new object, and the line to set,\n\"adjustment=...\".\n\nExit status: "
      "0 on success, 2 on a usage error or input that cannot be fitted (named on "
      "stderr).");
  cli.Text("reference", 0, "refs.csv", "The references' true volumes (required)", &opt.reference)
      .Value("method", 0, "ratio|ls",
             "ratio: mean of true/measured (default); ls: least squares through the origin",
             [&](const std::string& o, const std::string& v) {
               if (v != "ratio" && v != "ls")
                 throw UsageError(o + " '" + v + "': must be ratio or ls");
               opt.method = v;
             })
      .Flag("json", 0, "Print the fit as one JSON object instead of the report", &opt.json)
      .Flag("value", 0, "Print the factor alone (for adjustment=$(...))", &opt.value_only);
  opt.inputs = cli.Parse(argc, argv);
  if (opt.reference.empty()) throw UsageError("--reference refs.csv is required");
  if (opt.json && opt.value_only) throw UsageError("--json and --value exclude each other");
  if (opt.inputs.empty()) opt.inputs.push_back("-");
  return opt;
}

// The references paired with their measurements: by object-id when any
// measurement has one, else in order.
std::vector<Pair> ReadPairs(const Options& opt, bool* matched_by_id) {
  // References, in file order.
  std::vector<mcv::FitReference> refs;
  {
    std::ifstream in(opt.reference);
    if (!in) Fail("cannot read " + opt.reference);
    try {
      refs = mcv::ReadReferences(in, opt.reference);
    } catch (const mcv::FitInputError& e) {
      Fail(e.what());
    }
  }
  if (refs.empty()) Fail(opt.reference + ": no references");

  // Measurements.
  std::vector<mcv::FitMeasurement> measured;
  for (const std::string& path : opt.inputs) {
    std::ifstream file;
    std::istream* in = &std::cin;
    if (path != "-") {
      file.open(path);
      if (!file) Fail("cannot read " + path);
      in = &file;
    }
    std::vector<std::string> skipped;
    std::vector<mcv::FitMeasurement> more;
    std::string error;
    try {
      more = mcv::ReadMeasurements(*in, path, &skipped);
    } catch (const mcv::FitInputError& e) {
      error = e.what();
    }
    for (const std::string& s : skipped)
      std::fprintf(stderr, "mcv-fit-adjustment: %s\n", s.c_str());
    if (!error.empty()) Fail(error);
    measured.insert(measured.end(), more.begin(), more.end());
  }
  bool by_id = false;
  for (const mcv::FitMeasurement& m : measured) by_id = by_id || !m.id.empty();
  *matched_by_id = by_id;
  std::vector<Pair> pairs;
  if (by_id) {
    std::map<std::string, double> truth;
    for (const mcv::FitReference& r : refs) truth.emplace(r.id, r.true_volume_cm3);
    for (const mcv::FitMeasurement& m : measured) {
      const auto it = truth.find(m.id);
      if (m.id.empty() || it == truth.end()) {
        std::fprintf(stderr,
                     "mcv-fit-adjustment: measurement of object %s has no reference, skipped\n",
                     m.id.empty() ? "(no id)" : m.id.c_str());
        continue;
      }
      pairs.push_back({m.id, it->second, m.volume_cm3});
    }
  } else {
    if (measured.size() != refs.size())
      Fail("no object-id in the measurements and " + std::to_string(measured.size()) +
           " measurements for " + std::to_string(refs.size()) + " references");
    for (size_t i = 0; i < refs.size(); ++i)
      pairs.push_back({refs[i].id, refs[i].true_volume_cm3, measured[i].volume_cm3});
  }
  if (pairs.size() < 2)
    Fail("need at least two measured references, have " + std::to_string(pairs.size()));
  return pairs;
}

// The fit of both methods, and each object's residuals under the chosen one.
struct Result {
  size_t n = 0;
  double a_ratio = 0, se_ratio = 0, sd_ratio = 0, a_ls = 0, se_ls = 0;
  double a = 0, se = 0;               // the chosen method's
  double prediction_rel = 0;          // one new object: its ratio's scatter plus the fit's error
  double loo_mean_abs_rel = 0;        // left-out errors, mean absolute
  std::vector<double> adjusted, loo;  // per object: a m_i, and with i left out of the fit
};

Result FitAll(const std::vector<Pair>& pairs, bool ls) {
  Result r;
  r.n = pairs.size();
  const double n = static_cast<double>(r.n);
  r.a_ratio = Fit(pairs, false);
  r.a_ls = Fit(pairs, true);
  double ss = 0;
  for (const Pair& p : pairs) ss += std::pow(p.truth / p.measured - r.a_ratio, 2);
  r.sd_ratio = std::sqrt(ss / (n - 1));
  r.se_ratio = r.sd_ratio / std::sqrt(n);
  // Least squares through the origin: residual variance and the factor's SE.
  double rss = 0, smm = 0;
  for (const Pair& p : pairs) {
    rss += std::pow(p.truth - r.a_ls * p.measured, 2);
    smm += p.measured * p.measured;
  }
  r.se_ls = std::sqrt(rss / (n - 1) / smm);
  r.a = ls ? r.a_ls : r.a_ratio;
  r.se = ls ? r.se_ls : r.se_ratio;
  r.prediction_rel = r.sd_ratio * std::sqrt(1 + 1.0 / n) / r.a_ratio;
  double loo_sum = 0;
  for (size_t i = 0; i < r.n; ++i) {
    r.adjusted.push_back(r.a * pairs[i].measured);
    r.loo.push_back(Fit(pairs, ls, i) * pairs[i].measured);
    loo_sum += std::abs(r.loo.back() / pairs[i].truth - 1);
  }
  r.loo_mean_abs_rel = loo_sum / n;
  return r;
}

// --json: the fit as one JSON object.
void PrintJson(const Options& opt, const std::vector<Pair>& pairs, const Result& r) {
  std::ostringstream out;
  out.precision(6);
  out << "{\"adjustment\":" << r.a << ",\"stderr\":" << r.se << ",\"method\":\"" << opt.method
      << "\""
      << ",\"objects\":" << r.n << ",\"mean-ratio\":" << r.a_ratio
      << ",\"mean-ratio-stderr\":" << r.se_ratio << ",\"least-squares\":" << r.a_ls
      << ",\"least-squares-stderr\":" << r.se_ls << ",\"prediction-rel-error\":" << r.prediction_rel
      << ",\"residuals\":[";
  for (size_t i = 0; i < r.n; ++i) {
    const Pair& p = pairs[i];
    out << (i ? "," : "") << "{\"id\":\"" << p.id << "\",\"true\":" << p.truth
        << ",\"measured\":" << p.measured << ",\"adjusted\":" << r.adjusted[i]
        << ",\"rel-error\":" << r.adjusted[i] / p.truth - 1
        << ",\"loo-rel-error\":" << r.loo[i] / p.truth - 1 << "}";
  }
  out << "],\"loo-mean-abs-rel-error\":" << r.loo_mean_abs_rel << "}";
  std::printf("%s\n", out.str().c_str());
}

// The report a person reads: the objects, the factor, what to set.
void PrintReport(const Options& opt, const std::vector<Pair>& pairs, const Result& r, bool by_id) {
  using mcv::tool::Format;
  const bool ls = opt.method == "ls";
  std::printf("%zu reference objects, matched %s; method: %s\n\n", r.n,
              by_id ? "by object-id" : "in order",
              ls ? "least squares through the origin" : "mean ratio true / measured");
  size_t w = 6;
  for (const Pair& p : pairs) w = std::max(w, p.id.size());
  std::printf("%-*s %13s %13s %10s %13s %9s %14s\n", static_cast<int>(w), "object", "measured cm3",
              "true cm3", "ratio", "adjusted cm3", "error", "left out error");
  for (size_t i = 0; i < r.n; ++i) {
    const Pair& p = pairs[i];
    std::printf("%-*s %13.3f %13.3f %10.5f %13.3f %+8.2f %% %+12.2f %%\n", static_cast<int>(w),
                p.id.c_str(), p.measured, p.truth, p.truth / p.measured, r.adjusted[i],
                100 * (r.adjusted[i] / p.truth - 1), 100 * (r.loo[i] / p.truth - 1));
  }
  std::printf("\n%s\n", Format("adjustment %.6g +- %.2g (standard error, %s)", r.a, r.se,
                               ls ? "least squares" : "mean ratio")
                            .c_str());
  std::printf("%s\n", Format("  %s: %.6g +- %.2g", ls ? "mean ratio" : "least squares",
                             ls ? r.a_ratio : r.a_ls, ls ? r.se_ratio : r.se_ls)
                          .c_str());
  std::printf("  one new object of the class: within +- %.2f %% (one standard deviation)\n",
              100 * r.prediction_rel);
  std::printf("  objects left out of the fit: mean absolute error %.2f %%\n",
              100 * r.loo_mean_abs_rel);
  std::printf("\nset on mcvolume:\n  adjustment=%.6g\n", r.a);
}

// Fits the factor and prints it (--value), the JSON object (--json) or the
// report.
int Run(const Options& opt) {
  bool by_id = false;
  const std::vector<Pair> pairs = ReadPairs(opt, &by_id);
  const Result r = FitAll(pairs, opt.method == "ls");
  if (opt.value_only) std::printf("%.6g\n", r.a);
  else if (opt.json) PrintJson(opt, pairs, r);
  else PrintReport(opt, pairs, r, by_id);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return mcv::tool::Main("mcv-fit-adjustment", argc, argv, ParseArgs, Run);
}
