// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The tools' command line on GLib's GOption (tool.h).
#include "tool.h"

#include "config.h"

#include <glib.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <memory>

namespace mcv::tool {

const char* Version() { return MCV_VERSION; }

Options::Options(std::string name, std::vector<std::string> usage, std::string summary,
                 std::string description)
    : name_(std::move(name)),
      summary_(std::move(summary)),
      description_(std::move(description)),
      usage_(std::move(usage)) {}

Options::Entry& Options::Add(const char* name, char letter, const char* arg, const char* help) {
  entries_.push_back({name, arg ? arg : "", help, letter, true, {}});
  Entry& e = entries_.back();
  by_spelling_["--" + e.long_name] = &e;
  if (letter) by_spelling_[std::string("-") + letter] = &e;
  return e;
}

Options& Options::Flag(const char* name, char letter, const char* help, bool* out) {
  Entry& e = Add(name, letter, nullptr, help);
  e.takes_value = false;
  e.set = [out](const std::string&, const std::string&) { *out = true; };
  return *this;
}

Options& Options::Text(const char* name, char letter, const char* arg, const char* help,
                       std::string* out) {
  Add(name, letter, arg, help).set = [out](const std::string&, const std::string& v) { *out = v; };
  return *this;
}

Options& Options::Texts(const char* name, char letter, const char* arg, const char* help,
                        std::vector<std::string>* out) {
  Add(name, letter, arg, help).set = [out](const std::string&, const std::string& v) {
    out->push_back(v);
  };
  return *this;
}

Options& Options::Value(
    const char* name, char letter, const char* arg, const char* help,
    std::function<void(const std::string& option, const std::string& value)> set) {
  Add(name, letter, arg, help).set = std::move(set);
  return *this;
}

bool Options::Set(const std::string& spelling, const char* value, std::string* error) {
  const auto it = by_spelling_.find(spelling);
  if (it == by_spelling_.end()) {
    *error = "unknown option " + spelling;
    return false;
  }
  try {
    // Messages name the long spelling, whichever was typed.
    it->second->set("--" + it->second->long_name, value ? value : "");
    return true;
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
}

namespace {

// GOption's callback for every option: Options::Set, its refusal turned
// into the GError GOption reports (no exception may cross GLib's C frames).
gboolean OnOption(const gchar* option, const gchar* value, gpointer self, GError** error) {
  std::string message;
  if (static_cast<Options*>(self)->Set(option, value, &message)) return TRUE;
  g_set_error_literal(error, G_OPTION_ERROR, G_OPTION_ERROR_BAD_VALUE, message.c_str());
  return FALSE;
}

}  // namespace

std::string Options::Usage() const {
  std::string out;
  for (size_t i = 0; i < usage_.size(); ++i)
    out += (i ? "       " : "usage: ") + name_ + " " + usage_[i] + "\n";
  return out;
}

std::vector<std::string> Options::Parse(int argc, char** argv) {
  g_set_prgname(name_.c_str());
  std::vector<GOptionEntry> table;
  for (const Entry& e : entries_) {
    GOptionEntry g{};
    g.long_name = e.long_name.c_str();
    g.short_name = e.letter;
    // FILENAME: the value's bytes as given, not converted from the locale's
    // charset (which refuses a UTF-8 path under LANG=C).
    g.flags = e.takes_value ? G_OPTION_FLAG_FILENAME : G_OPTION_FLAG_NO_ARG;
    g.arg = G_OPTION_ARG_CALLBACK;
    g.arg_data = reinterpret_cast<gpointer>(&OnOption);
    g.description = e.help.c_str();
    g.arg_description = e.takes_value ? e.arg.c_str() : nullptr;
    table.push_back(g);
  }
  gboolean help = FALSE, version = FALSE;
  table.push_back({"help", 'h', G_OPTION_FLAG_NONE, G_OPTION_ARG_NONE, &help,
                   "Print this help and exit", nullptr});
  table.push_back({"version", 0, G_OPTION_FLAG_NONE, G_OPTION_ARG_NONE, &version,
                   "Print the program's name and version, and exit", nullptr});
  table.push_back({});

  const std::unique_ptr<GOptionContext, void (*)(GOptionContext*)> context(
      g_option_context_new(nullptr), g_option_context_free);
  // --help is ours: GOption's usage line shows neither the operands nor the
  // several forms of a tool.
  g_option_context_set_help_enabled(context.get(), FALSE);
  GOptionGroup* group = g_option_group_new(nullptr, nullptr, nullptr, this, nullptr);
  g_option_group_add_entries(group, table.data());
  g_option_context_set_main_group(context.get(), group);
  g_option_context_set_summary(context.get(), summary_.c_str());
  if (!description_.empty()) g_option_context_set_description(context.get(), description_.c_str());

  std::vector<char*> args(argv, argv + argc);
  args.push_back(nullptr);
  int count = argc;
  char** data = args.data();
  GError* error = nullptr;
  if (!g_option_context_parse(context.get(), &count, &data, &error)) {
    const std::string message = error ? error->message : "cannot parse the arguments";
    g_clear_error(&error);
    throw UsageError(message);
  }
  if (help) {
    char* text = g_option_context_get_help(context.get(), TRUE, nullptr);
    std::string body = text ? text : "";
    g_free(text);
    const size_t blank = body.find("\n\n");  // after GOption's "Usage:" line
    body = blank == std::string::npos ? body : body.substr(blank + 2);
    if (!body.empty() && body.back() != '\n') body += '\n';
    std::printf("%s\n%s", Usage().c_str(), body.c_str());
    std::fflush(stdout);
    std::exit(0);
  }
  if (version) {
    std::printf("%s %s\n", name_.c_str(), Version());
    std::fflush(stdout);
    std::exit(0);
  }
  return std::vector<std::string>(data + 1, data + count);
}

void Options::ParseOptions(int argc, char** argv) {
  const std::vector<std::string> operands = Parse(argc, argv);
  if (!operands.empty()) throw UsageError("unexpected argument '" + operands[0] + "'");
}

double Number(const std::string& option, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = text.empty() ? NAN : std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v) || errno == ERANGE)
    throw UsageError(option + " '" + text + "': not a number");
  return v;
}

uint64_t Count(const std::string& option, const std::string& text, uint64_t min) {
  char* end = nullptr;
  errno = 0;
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  const unsigned long long v = digits ? std::strtoull(text.c_str(), &end, 10) : 0;
  if (!digits || errno == ERANGE) throw UsageError(option + " '" + text + "': not a whole number");
  if (v < min) throw UsageError(option + " " + text + ": must be at least " + std::to_string(min));
  return v;
}

}  // namespace mcv::tool
