// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// mcv-fit-adjustment: the adjustment factor of a product class from
// measurements of reference objects of known volume.
//
//   mcv-fit-adjustment --reference refs.csv [--method ratio|ls] [--value]
//                      measurements.jsonl [more.jsonl ...]
//
// refs.csv: lines "id,true_volume_cm3" (a header line and # comments are
// skipped). The measurements are mcvolume's JSON lines; each is matched to
// a reference by its "object-id", or, when no line has one, by order (the
// i-th measurement is the i-th reference). The fit uses "raw-volume" (before
// any adjustment already applied), else "volume".
//
// The default estimator is the mean ratio a = mean(t_i / m_i) with standard
// error sd(t/m) / sqrt(n): a visual hull's excess is a fraction of the
// object's volume set by its shape, not a fixed amount, so the ratios of one
// class scatter alike whatever the size and each object counts once. The
// least-squares factor through the origin, a = sum(t m) / sum(m^2)
// (--method ls), weights objects by m^2, i.e. is right for an additive error;
// both are printed. Output: a JSON object with the adjustment, its standard
// error, the prediction error for one new object, and per-object residuals,
// each also left out of the fit (leave-one-out); --value prints the number
// alone, for `mcvolume adjustment=$(mcv-fit-adjustment --value ...)`.
#include "fit_input.h"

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

[[noreturn]] void Fail(const std::string& what) {
  std::fprintf(stderr, "mcv-fit-adjustment: %s\n", what.c_str());
  std::exit(2);
}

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
  bool help = false;
  std::vector<std::string> inputs;  // "-": standard input
};

constexpr char kUsage[] =
    "usage: mcv-fit-adjustment --reference refs.csv [--method ratio|ls] [--value] "
    "measurements.jsonl...\n";

Options ParseArgs(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--reference" && i + 1 < argc) {
      opt.reference = argv[++i];
    } else if (a == "--method" && i + 1 < argc) {
      opt.method = argv[++i];
    } else if (a == "--value") {
      opt.value_only = true;
    } else if (a == "-h" || a == "--help") {
      opt.help = true;
      return opt;
    } else if (!a.empty() && a[0] == '-' && a != "-") {
      Fail("unknown option " + a);
    } else {
      opt.inputs.push_back(a);
    }
  }
  if (opt.reference.empty()) Fail("--reference refs.csv is required");
  if (opt.method != "ratio" && opt.method != "ls") Fail("--method must be ratio or ls");
  if (opt.inputs.empty()) opt.inputs.push_back("-");
  return opt;
}

// The references paired with their measurements: by object-id when any
// measurement has one, else in order.
std::vector<Pair> ReadPairs(const Options& opt) {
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

// Fits the factor and prints it (--value) or the JSON object.
int Run(const Options& opt) {
  const std::vector<Pair> pairs = ReadPairs(opt);
  const size_t n = pairs.size();
  const double a_ratio = Fit(pairs, false), a_ls = Fit(pairs, true);
  double ss = 0;
  for (const Pair& p : pairs) ss += std::pow(p.truth / p.measured - a_ratio, 2);
  const double sd_ratio = std::sqrt(ss / (n - 1));
  const double se_ratio = sd_ratio / std::sqrt(double(n));
  // Least squares through the origin: residual variance and the factor's SE.
  double rss = 0, smm = 0;
  for (const Pair& p : pairs) {
    rss += std::pow(p.truth - a_ls * p.measured, 2);
    smm += p.measured * p.measured;
  }
  const double se_ls = std::sqrt(rss / (n - 1) / smm);
  const bool ls = opt.method == "ls";
  const double a = ls ? a_ls : a_ratio, se = ls ? se_ls : se_ratio;
  if (opt.value_only) {
    std::printf("%.6g\n", a);
    return 0;
  }
  std::ostringstream out;
  out.precision(6);
  out << "{\"adjustment\":" << a << ",\"stderr\":" << se << ",\"method\":\"" << opt.method << "\""
      << ",\"objects\":" << n << ",\"mean-ratio\":" << a_ratio
      << ",\"mean-ratio-stderr\":" << se_ratio << ",\"least-squares\":" << a_ls
      << ",\"least-squares-stderr\":"
      << se_ls
      // One new object of the class: its ratio scatters by sd, plus the fit's own error.
      << ",\"prediction-rel-error\":" << sd_ratio * std::sqrt(1 + 1.0 / n) / a_ratio
      << ",\"residuals\":[";
  double loo_sum = 0;
  for (size_t i = 0; i < n; ++i) {
    const Pair& p = pairs[i];
    const double fit = a * p.measured, loo = Fit(pairs, ls, i) * p.measured;
    loo_sum += std::abs(loo / p.truth - 1);
    out << (i ? "," : "") << "{\"id\":\"" << p.id << "\",\"true\":" << p.truth
        << ",\"measured\":" << p.measured << ",\"adjusted\":" << fit
        << ",\"rel-error\":" << fit / p.truth - 1 << ",\"loo-rel-error\":" << loo / p.truth - 1
        << "}";
  }
  out << "],\"loo-mean-abs-rel-error\":" << loo_sum / n << "}";
  std::printf("%s\n", out.str().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = ParseArgs(argc, argv);
  if (opt.help) {
    std::printf("%s", kUsage);
    return 0;
  }
  return Run(opt);
}
