// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// What the command-line tools in tools/ share: main() (parse the arguments,
// run, and turn what was thrown into a message on stderr and an exit
// status), and printf-style formatting into a string.
#pragma once

#include <cstdarg>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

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
// is printed as "NAME: message" before the usage.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// An argument naming something that is not there (a scene, a file's entry):
// exit status 2, the message without the usage.
struct NotFoundError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Returns run(parse(argc, argv)); any other exception is "NAME: message",
// exit status 1.
template <typename Parse, typename Run>
int Main(const char* name, const char* usage, int argc, char** argv, const Parse& parse,
         const Run& run) {
  try {
    return run(parse(argc, argv));
  } catch (const UsageError& e) {
    if (*e.what()) std::fprintf(stderr, "%s: %s\n", name, e.what());
    std::fprintf(stderr, "%s", usage);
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
