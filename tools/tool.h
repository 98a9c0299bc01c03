// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// What the command-line tools (tools/, calibration/mcv-calibrate) share:
// their options, parsed with GLib's GOption (--opt=value and --opt value,
// --help, --version), main() (parse the arguments, run, and turn what was
// thrown into a message on stderr and an exit status), and printf-style
// formatting into a string.
#pragma once

#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <functional>
#include <list>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcv::tool {

// printf's format and arguments as a string, however long.
inline std::string Format(const char* fmt, ...) {
  va_list ap, again;
  va_start(ap, fmt);
  va_copy(again, ap);
  const int n = std::vsnprintf(nullptr, 0, fmt, ap);
  va_end(ap);
  std::string out(n > 0 ? static_cast<size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(&out[0], out.size() + 1, fmt, again);
  va_end(again);
  return out;
}

// Arguments that cannot be run: exit status 2. Its message, when it has one,
// is printed as "NAME: message", followed by where to find the options.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// An argument naming something that is not there (a scene, a file's entry):
// exit status 2, the message alone.
struct NotFoundError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The project's version (project() in meson.build), as --version prints it.
const char* Version();

// A tool's command line. Each option is declared with its long name (without
// "--"), an optional one-letter name, the name of its value as --help shows
// it ("DIR", "N") and what it means; its value is stored, or handed to a
// setter that checks it. Parse() then takes `--name=value`, `--name value`,
// `-n value`, in any order among the operands (the arguments that are not
// options, e.g. input files; "-" is one). --help (-h) prints the usage lines,
// the summary, every option and the description, and exits 0; --version
// prints "NAME VERSION" and exits 0.
class Options {
 public:
  // `usage`: the ways to run the tool, each without the tool's name
  // ("--out DIR [--quick]"); `summary`: what it does; `description`: what
  // it reads and writes, and its exit status (printed after the options).
  Options(std::string name, std::vector<std::string> usage, std::string summary,
          std::string description);
  Options(const Options&) = delete;
  Options& operator=(const Options&) = delete;

  // An option without a value: sets *out to true.
  Options& Flag(const char* name, char letter, const char* help, bool* out);
  // An option with a string value; given again, the last one counts.
  Options& Text(const char* name, char letter, const char* arg, const char* help, std::string* out);
  // An option that may be given more than once: every value, in order.
  Options& Texts(const char* name, char letter, const char* arg, const char* help,
                 std::vector<std::string>* out);
  // An option whose value `set` checks and stores; `set` throws UsageError
  // (see Number, Count) for a value it does not take.
  Options& Value(const char* name, char letter, const char* arg, const char* help,
                 std::function<void(const std::string& option, const std::string& value)> set);

  // Parses the command line; returns the operands in order. Throws
  // UsageError naming the option (and the value) it cannot take.
  std::vector<std::string> Parse(int argc, char** argv);
  // Parse() for a tool that takes no operands: one is a UsageError.
  void ParseOptions(int argc, char** argv);

  const std::string& name() const { return name_; }
  // The usage lines ("usage: NAME ...\n       NAME ...\n").
  std::string Usage() const;
  // Hands `value` to the option spelled `spelling` ("--name" or "-n");
  // false with *error when it does not take it. Parse() calls it.
  bool Set(const std::string& spelling, const char* value, std::string* error);

 private:
  struct Entry {
    std::string long_name, arg, help;
    char letter = 0;
    bool takes_value = true;
    std::function<void(const std::string& option, const std::string& value)> set;
  };
  Entry& Add(const char* name, char letter, const char* arg, const char* help);

  std::string name_, summary_, description_;
  std::vector<std::string> usage_;
  std::list<Entry> entries_;                   // stable addresses: GOption keeps pointers into them
  std::map<std::string, Entry*> by_spelling_;  // "--name" and "-n"
};

// The value of `option` as a finite number, all of `text`; else UsageError
// "--option 'text': not a number".
double Number(const std::string& option, const std::string& text);
// The value of `option` as a whole number >= `min`, all of `text`; else
// UsageError "--option 'text': not a whole number" (or "... below MIN").
uint64_t Count(const std::string& option, const std::string& text, uint64_t min = 0);

// Returns run(parse(argc, argv)); a UsageError is "NAME: message" and a
// pointer to --help, exit status 2; a NotFoundError "NAME: message", exit
// status 2; any other exception "NAME: message", exit status 1.
template <typename Parse, typename Run>
int Main(const char* name, int argc, char** argv, const Parse& parse, const Run& run) {
  try {
    return run(parse(argc, argv));
  } catch (const UsageError& e) {
    if (*e.what()) std::fprintf(stderr, "%s: %s\n", name, e.what());
    std::fprintf(stderr, "Run '%s --help' for its usage and options.\n", name);
    return 2;
  } catch (const NotFoundError& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 1;
  }
}

}  // namespace mcv::tool
