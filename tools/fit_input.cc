// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "fit_input.h"

#include <json-glib/json-glib.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <memory>

namespace mcv {

namespace {

std::string Trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  size_t i = 0;
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  return s.substr(i);
}

std::string Where(const std::string& name, int line) {
  return name + ":" + std::to_string(line) + ": ";
}

// Calls each(line, number) with every line of `in`, trimmed, numbered from 1.
template <typename Each>
void ForEachLine(std::istream& in, const Each& each) {
  std::string line;
  int number = 0;
  while (std::getline(in, line)) each(Trim(line), ++number);
}

}  // namespace

bool ParseFiniteDouble(const std::string& s, double* v) {
  if (s.empty() || s == "null") return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && std::isfinite(*v);
}

std::vector<FitReference> ReadReferences(std::istream& in, const std::string& name) {
  std::vector<FitReference> refs;
  ForEachLine(in, [&](const std::string& line, int number) {
    if (line.empty() || line[0] == '#') return;
    const size_t comma = line.find(',');
    if (comma == std::string::npos)
      throw FitInputError(Where(name, number) + "expected id,true_volume_cm3");
    const std::string id = Trim(line.substr(0, comma));
    double v;
    if (!ParseFiniteDouble(Trim(line.substr(comma + 1)), &v)) {
      if (refs.empty()) return;  // a header line
      throw FitInputError(Where(name, number) + "not a volume: " + line);
    }
    if (v <= 0) throw FitInputError(Where(name, number) + "volume must be positive");
    refs.push_back({id, v});
  });
  return refs;
}

namespace {

// One JSON value of the stream: its text and the line it starts on.
struct JsonText {
  std::string text;
  int line = 0;
};

// Deeper than this is no record (and would only make a parser recurse).
constexpr int kMaxDepth = 32;

// Cuts the stream into its top-level JSON values ('{' or '[' up to its
// match, strings and their escapes respected), for json-glib to parse one at
// a time: its parser reads one value and ignores what follows it. A line
// that does not start a value is skipped; text after a value on its line
// is an error, as is a value nested too deep or cut off by the end.
std::vector<JsonText> SplitValues(const std::string& s, const std::string& name) {
  std::vector<JsonText> values;
  int line = 1;
  size_t i = 0;
  bool after_value = false;  // on the line where a value ended
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\n') {
      ++line, ++i;
      after_value = false;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (c != '{' && c != '[') {
      if (after_value) throw FitInputError(Where(name, line) + "text after the JSON value");
      while (i < s.size() && s[i] != '\n') ++i;  // not JSON: a log's other line
      continue;
    }
    JsonText v;
    v.line = line;
    const size_t start = i;
    int depth = 0;
    bool in_string = false;
    for (; i < s.size(); ++i) {
      const char d = s[i];
      if (d == '\n') ++line;
      if (in_string) {
        if (d == '\\') {
          if (i + 1 < s.size() && s[i + 1] == '\n') ++line;
          ++i;
        } else if (d == '"') {
          in_string = false;
        }
      } else if (d == '"') {
        in_string = true;
      } else if (d == '{' || d == '[') {
        if (++depth > kMaxDepth)
          throw FitInputError(Where(name, line) + "JSON nested more than " +
                              std::to_string(kMaxDepth) + " deep: not a measurement record");
      } else if (d == '}' || d == ']') {
        if (--depth == 0) {
          ++i;
          break;
        }
      }
    }
    if (depth != 0)
      throw FitInputError(Where(name, v.line) + "a JSON value not closed before the end");
    v.text = s.substr(start, i - start);
    values.push_back(std::move(v));
    after_value = true;
  }
  return values;
}

// json-glib's message ("<data>:2:8: Parse error: ...") with the line made
// the stream's.
std::string ParseError(const GError* error, const std::string& name, int first_line) {
  const std::string message = error ? error->message : "not JSON";
  unsigned line = 0, column = 0;
  int used = 0;
  if (std::sscanf(message.c_str(), "<data>:%u:%u: %n", &line, &column, &used) == 2 && used > 0 &&
      line > 0)
    return Where(name, first_line + static_cast<int>(line) - 1) + "not JSON (column " +
           std::to_string(column) + "): " + message.substr(used);
  return Where(name, first_line) + "not JSON: " + message;
}

// The number of `key` in the record: NaN when absent or null; an error
// when it is there but no number.
double NumberField(JsonObject* record, const char* key, const std::string& where) {
  JsonNode* node = json_object_get_member(record, key);
  if (!node || JSON_NODE_HOLDS_NULL(node)) return NAN;
  const GType type = JSON_NODE_HOLDS_VALUE(node) ? json_node_get_value_type(node) : G_TYPE_NONE;
  if (type != G_TYPE_DOUBLE && type != G_TYPE_INT64)
    throw FitInputError(where + "\"" + key + "\" is not a number");
  const double v = json_node_get_double(node);
  if (!std::isfinite(v)) throw FitInputError(where + "\"" + key + "\" is not a finite number");
  return v;
}

// "object-id": "" when absent or null, else a whole number >= 0.
std::string IdField(JsonObject* record, const std::string& where) {
  JsonNode* node = json_object_get_member(record, "object-id");
  if (!node || JSON_NODE_HOLDS_NULL(node)) return "";
  if (!JSON_NODE_HOLDS_VALUE(node) || json_node_get_value_type(node) != G_TYPE_INT64 ||
      json_node_get_int(node) < 0)
    throw FitInputError(where + "\"object-id\" is not a whole number >= 0 or null");
  return std::to_string(json_node_get_int(node));
}

// The measurement of one record, or none (skipped) when its volume is not
// positive.
void ReadRecord(JsonNode* node, const std::string& where, std::vector<FitMeasurement>* out,
                std::vector<std::string>* skipped) {
  if (!JSON_NODE_HOLDS_OBJECT(node)) throw FitInputError(where + "a record must be a JSON object");
  JsonObject* record = json_node_get_object(node);
  double v = NumberField(record, "raw-volume", where);
  if (std::isnan(v)) v = NumberField(record, "volume", where);
  if (std::isnan(v)) throw FitInputError(where + "no volume (\"raw-volume\" or \"volume\")");
  const std::string id = IdField(record, where);
  if (v <= 0) {
    char text[64];
    std::snprintf(text, sizeof text, "volume %g skipped", v);
    if (skipped) skipped->push_back(where + text);
    return;
  }
  out->push_back({id, v});
}

}  // namespace

std::vector<FitMeasurement> ReadMeasurements(std::istream& in, const std::string& name,
                                             std::vector<std::string>* skipped) {
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<FitMeasurement> measured;
  for (const JsonText& value : SplitValues(text, name)) {
    const std::unique_ptr<JsonParser, void (*)(gpointer)> parser(json_parser_new(), g_object_unref);
    // json-glib takes UTF-8 only; the fields read are numbers, so bytes
    // that are not UTF-8 (in a note, a view name) become U+FFFD rather than
    // cost the record.
    const std::unique_ptr<gchar, void (*)(gpointer)> utf8(
        g_utf8_make_valid(value.text.data(), static_cast<gssize>(value.text.size())), g_free);
    GError* error = nullptr;
    if (!json_parser_load_from_data(parser.get(), utf8.get(), -1, &error)) {
      const std::string message = ParseError(error, name, value.line);
      g_clear_error(&error);
      throw FitInputError(message);
    }
    JsonNode* root = json_parser_get_root(parser.get());
    const std::string where = Where(name, value.line);
    if (root && JSON_NODE_HOLDS_ARRAY(root)) {
      JsonArray* records = json_node_get_array(root);
      const guint n = json_array_get_length(records);
      for (guint k = 0; k < n; ++k)
        ReadRecord(json_array_get_element(records, k),
                   where + "record " + std::to_string(k + 1) + " of the array: ", &measured,
                   skipped);
    } else if (root) {
      ReadRecord(root, where, &measured, skipped);
    }
  }
  return measured;
}

}  // namespace mcv
