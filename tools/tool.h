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

// printf's format and arguments as a string, cut after kMaxChars characters
// as a fixed buffer of kMaxChars + 1 bytes cuts it.
template <size_t kMaxChars>
std::string Format(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  char buf[kMaxChars + 1];
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  return buf;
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
