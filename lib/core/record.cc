// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/record.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <type_traits>
#include <utility>

namespace mcv {

namespace {

// Shortest decimal that reads back to the same double ("%.17g" trimmed).
std::string Number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

}  // namespace

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

namespace {

// Whether `got` prints as `want` does: equal, or both not finite (null).
bool SameAsPrinted(double got, double want) {
  if (!std::isfinite(want)) return !std::isfinite(got);
  return got == want && std::signbit(got) == std::signbit(want);
}

// An x near `guess` (and > 0 when `positive`) with f(x) printing as
// `target`: the value a record holds for one it reports scaled. Records
// ToJson wrote always have one within a few ulps of the quotient.
template <class F>
bool Solve(double target, double guess, bool positive, F f, double* out) {
  if (std::isnan(guess)) return false;
  double up = guess, down = guess;
  for (int i = 0; i < 64; ++i) {
    for (double x : {up, down}) {
      if ((!positive || x > 0) && SameAsPrinted(f(x), target)) {
        *out = x;
        return true;
      }
    }
    up = std::nextafter(up, HUGE_VAL);
    down = std::nextafter(down, -HUGE_VAL);
  }
  return false;
}

// The mm^3 a record holds for `cm3` as it reports it.
bool Mm3FromCm3(double cm3, double* mm3) {
  if (!std::isfinite(cm3)) {
    *mm3 = cm3;  // NaN, or an infinity that prints as null too
    return true;
  }
  return Solve(
      cm3, cm3 * 1000.0, false, [](double x) { return x / 1000.0; }, mm3);
}

template <class R>
void Visit(R& r, RecordFieldVisitor& v) {
  constexpr bool kFill = !std::is_const_v<R>;
  const bool fills = v.Fills();
  auto& e = r.estimate;
  // A value the record holds in mm^3 and reports in cm^3.
  auto cm3 = [&](const char* name, auto& mm3, bool* present) {
    double x = mm3 / 1000.0;
    v.Number(name, x, present);
    if constexpr (kFill) {
      if ((!present || *present) && !Mm3FromCm3(x, &mm3))
        v.Refuse(name, "a volume beyond what the record holds");
    }
  };
  auto number = [&](const char* name, auto& value) {
    double x = value;
    v.Number(name, x, nullptr);
    if constexpr (kFill) value = x;
  };
  auto count = [&](const char* name, auto& value) {
    uint64_t x = value;
    v.Count(name, x);
    if constexpr (kFill) value = x;
  };
  auto time = [&](const char* name, auto& value) {
    int64_t x = value;
    v.TimeOrNull(name, x);
    if constexpr (kFill) value = x;
  };
  auto text = [&](const char* name, auto& value) {
    std::string x = value;
    v.Text(name, x, nullptr);
    if constexpr (kFill) value = x;
  };
  auto names = [&](const char* name, auto& value) {
    std::vector<std::string> x = value;
    v.Names(name, x);
    if constexpr (kFill) value = x;
  };

  cm3("volume", e.volume_mm3, nullptr);
  cm3("stderr", e.stderr_mm3, nullptr);
  cm3("raw-volume", e.raw_volume_mm3, nullptr);
  number("adjustment", e.adjustment);
  count("points", e.points);
  count("hits", e.hits);
  {
    const double expected = e.hit_fraction();
    double x = expected;
    v.Number("hit-fraction", x, nullptr);  // derived: checked, not stored
    if (kFill && !SameAsPrinted(x, expected)) v.Refuse("hit-fraction", "not hits / points");
  }
  {
    Box x = e.box;
    v.BoxField("box", x);
    if constexpr (kFill) e.box = x;
  }
  cm3("box-volume", e.box_volume_mm3, nullptr);
  {
    int x = r.views;
    v.SmallCount("views", x);
    if constexpr (kFill) r.views = x;
  }
  {
    bool x = r.complete;
    v.Flag("complete", x);
    if constexpr (kFill) r.complete = x;
  }
  {
    int64_t x = r.object_id;
    v.IntegerOrNull("object-id", x);
    if constexpr (kFill) r.object_id = x;
  }
  count("set", r.set_index);
  time("pts", r.pts_ns);
  time("running-time", r.running_time_ns);
  {
    // The record holds a density; it reports the mass it gives.
    bool present = r.has_mass();
    double mass = present ? r.mass_g() : 0.0;
    if (present || fills) v.Number("mass", mass, &present);
    if constexpr (kFill) {
      if (!present) {
        r.density_g_cm3 = 0;
      } else {
        const double volume = r.volume_cm3();
        auto gives = [volume](double d) { return volume * d; };
        double density = 0;
        // +inf gives a mass that prints as null for every volume.
        const double guess = !std::isfinite(mass) ? HUGE_VAL : volume == 0 ? 1.0 : mass / volume;
        if (Solve(mass, guess, true, gives, &density) ||
            (mass == 0 &&
             Solve(mass, std::numeric_limits<double>::denorm_min(), true, gives, &density)))
          r.density_g_cm3 = density;
        else v.Refuse("mass", "no density gives it from the volume");
      }
    }
  }
  text("sampler", r.sampler);
  text("bounds", r.bounds);
  names("missing", r.missing);
  names("incomplete-views", r.incomplete_views);
  names("shared-views", r.shared_views);
  names("inconsistent-views", r.inconsistent_views);
  text("id", r.id);
  text("utc", r.utc);
  text("lane", r.lane);
  text("software", r.software);
  count("seed", r.seed);
  text("calibration", r.calibration);
  {
    bool present = !r.sets.empty();
    std::vector<uint64_t> x = r.sets;
    if (present || fills) v.SetList("sets", x, &present);
    if constexpr (kFill) {
      if (present && x.empty()) v.Refuse("sets", "empty (the field is absent then)");
      r.sets = present ? x : std::vector<uint64_t>{};
    }
  }
  {
    bool present = r.spread_mm3 >= 0;
    double x = present ? r.spread_mm3 : 0.0;
    if (present || fills) cm3("spread", x, &present);
    if constexpr (kFill) {
      if (present && std::isnan(x)) x = HUGE_VAL;  // null: a spread too large to print
      if (present && !(x >= 0)) v.Refuse("spread", "negative");
      r.spread_mm3 = present ? x : -1.0;
    }
  }
  // combine=passage: the passage's own fields beside the sets' median.
  {
    bool present = r.views_used >= 0;
    int x = present ? r.views_used : 0;
    if (present || fills) v.OptionalCount("views-used", x, &present);
    if constexpr (kFill) {
      if (present && x < 0) v.Refuse("views-used", "negative");
      r.views_used = present ? x : -1;
    }
  }
  {
    bool present = r.alignment_residual_mm >= 0;
    double x = present ? r.alignment_residual_mm : 0.0;
    if (present || fills) v.Number("alignment-residual", x, &present);
    if constexpr (kFill) {
      if (present && std::isnan(x)) x = HUGE_VAL;  // null: a residual too large to print
      if (present && !(x >= 0)) v.Refuse("alignment-residual", "negative");
      r.alignment_residual_mm = present ? x : -1.0;
    }
  }
  {
    bool present = r.set_volume_mm3 >= 0;
    double x = present ? r.set_volume_mm3 : 0.0;
    if (present || fills) cm3("set-volume", x, &present);
    if constexpr (kFill) {
      if (present && std::isnan(x)) x = HUGE_VAL;
      if (present && !(x >= 0)) v.Refuse("set-volume", "negative");
      r.set_volume_mm3 = present ? x : -1.0;
    }
  }
  {
    bool present = !r.note.empty();
    std::string x = r.note;
    if (present || fills) v.Text("note", x, &present);
    if constexpr (kFill) {
      if (present && x.empty()) v.Refuse("note", "empty (the field is absent then)");
      r.note = present ? x : std::string();
    }
  }
}

class JsonWriter : public RecordFieldVisitor {
 public:
  std::string Line() { return out_.str() + '}'; }

  void Number(const char* name, double& value, bool*) override { Key(name) << mcv::Number(value); }
  void Count(const char* name, uint64_t& value) override { Key(name) << value; }
  void SmallCount(const char* name, int& value) override { Key(name) << value; }
  void IntegerOrNull(const char* name, int64_t& value) override { OrNull(name, value); }
  void TimeOrNull(const char* name, int64_t& ns) override { OrNull(name, ns); }
  void Flag(const char* name, bool& value) override { Key(name) << (value ? "true" : "false"); }
  void Text(const char* name, std::string& value, bool*) override {
    Key(name) << JsonString(value);
  }
  void Names(const char* name, std::vector<std::string>& value) override {
    Key(name) << '[';
    for (size_t i = 0; i < value.size(); ++i) out_ << (i ? "," : "") << JsonString(value[i]);
    out_ << ']';
  }
  void BoxField(const char* name, Box& b) override {
    Key(name) << '[' << mcv::Number(b.x_l) << ',' << mcv::Number(b.x_u) << ',' << mcv::Number(b.y_l)
              << ',' << mcv::Number(b.y_u) << ',' << mcv::Number(b.z_l) << ',' << mcv::Number(b.z_u)
              << ']';
  }
  void SetList(const char* name, std::vector<uint64_t>& value, bool*) override {
    Key(name) << '[';
    for (size_t i = 0; i < value.size(); ++i) out_ << (i ? "," : "") << value[i];
    out_ << ']';
  }

 private:
  std::ostringstream& Key(const char* name) {
    out_ << (first_ ? "{" : ",") << JsonString(name) << ':';
    first_ = false;
    return out_;
  }
  void OrNull(const char* name, int64_t value) {
    if (value >= 0) Key(name) << value;
    else Key(name) << "null";
  }
  std::ostringstream out_;
  bool first_ = true;
};

// ---- Reading: a small parser of the flat objects ToJson writes.

struct JsonItem {
  enum Kind { kNull, kBool, kNumber, kString, kArray } kind = kNull;
  bool flag = false;
  std::string text;             // the number's or string's text (unescaped)
  std::vector<JsonItem> items;  // kArray: numbers, nulls or strings
  size_t offset = 0;
};

class JsonParser {
 public:
  explicit JsonParser(const std::string& s) : s_(s) {}

  // The keys and values of the object `s` is, in order.
  bool Object(std::vector<std::pair<std::string, JsonItem>>* fields, std::string* error) {
    Space();
    if (!Eat('{')) return Fail("expected '{'", error);
    Space();
    if (Eat('}')) return End(error);
    for (;;) {
      Space();
      JsonItem key;
      if (Peek() != '"' || !String(&key, error)) return Fail("expected a key", error);
      Space();
      if (!Eat(':')) return Fail("expected ':' after \"" + key.text + "\"", error);
      Space();
      JsonItem value;
      if (!Value(&value, true, error)) return false;
      fields->emplace_back(key.text, std::move(value));
      Space();
      if (Eat(',')) continue;
      if (Eat('}')) return End(error);
      return Fail("expected ',' or '}'", error);
    }
  }

 private:
  bool End(std::string* error) {
    Space();
    return pos_ == s_.size() || Fail("text after the object", error);
  }
  bool Fail(const std::string& what, std::string* error) {
    if (error->empty()) *error = what + " at offset " + std::to_string(pos_);
    return false;
  }
  char Peek() const { return pos_ < s_.size() ? s_[pos_] : '\0'; }
  bool Eat(char c) {
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  void Space() {
    while (pos_ < s_.size() &&
           (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\r' || s_[pos_] == '\n'))
      ++pos_;
  }
  bool Word(const char* w) {
    const size_t n = std::strlen(w);
    if (s_.compare(pos_, n, w) != 0) return false;
    pos_ += n;
    return true;
  }

  bool Value(JsonItem* out, bool arrays, std::string* error) {
    out->offset = pos_;
    const char c = Peek();
    if (c == '"') return String(out, error);
    if (c == '[' && arrays) {
      ++pos_;
      out->kind = JsonItem::kArray;
      Space();
      if (Eat(']')) return true;
      for (;;) {
        Space();
        JsonItem item;
        if (!Value(&item, false, error)) return false;
        if (item.kind == JsonItem::kBool) return Fail("true or false in an array", error);
        out->items.push_back(std::move(item));
        Space();
        if (Eat(',')) continue;
        if (Eat(']')) return true;
        return Fail("expected ',' or ']'", error);
      }
    }
    if (Word("null")) return true;
    if (Word("true") || Word("false")) {
      out->kind = JsonItem::kBool;
      out->flag = s_[out->offset] == 't';
      return true;
    }
    if (c == '-' || (c >= '0' && c <= '9')) return NumberText(out, error);
    return Fail(c == '[' ? "an array in an array" : "expected a value", error);
  }

  // JSON's number grammar: -?(0|[1-9][0-9]*)(.[0-9]+)?([eE][+-]?[0-9]+)?
  bool NumberText(JsonItem* out, std::string* error) {
    const size_t start = pos_;
    auto digits = [this] {
      const size_t from = pos_;
      while (pos_ < s_.size() && s_[pos_] >= '0' && s_[pos_] <= '9') ++pos_;
      return pos_ - from;
    };
    Eat('-');
    if (Eat('0')) {
      if (Peek() >= '0' && Peek() <= '9') return Fail("a number with a leading 0", error);
    } else if (!digits()) {
      return Fail("a number without digits", error);
    }
    if (Eat('.') && !digits()) return Fail("a number without digits after '.'", error);
    if (Eat('e') || Eat('E')) {
      if (!Eat('+')) Eat('-');
      if (!digits()) return Fail("a number without an exponent", error);
    }
    out->kind = JsonItem::kNumber;
    out->text = s_.substr(start, pos_ - start);
    return true;
  }

  bool String(JsonItem* out, std::string* error) {
    out->offset = pos_;
    out->kind = JsonItem::kString;
    ++pos_;  // the opening quote
    for (;;) {
      if (pos_ >= s_.size()) return Fail("a string without its closing quote", error);
      const unsigned char c = s_[pos_++];
      if (c == '"') return true;
      if (c < 0x20) return Fail("a control character in a string", error);
      if (c != '\\') {
        out->text += static_cast<char>(c);
        continue;
      }
      const char e = Peek();
      ++pos_;
      switch (e) {
        case '"': out->text += '"'; break;
        case '\\': out->text += '\\'; break;
        case '/': out->text += '/'; break;
        case 'b': out->text += '\b'; break;
        case 'f': out->text += '\f'; break;
        case 'n': out->text += '\n'; break;
        case 'r': out->text += '\r'; break;
        case 't': out->text += '\t'; break;
        case 'u': {
          unsigned code = 0;
          for (int i = 0; i < 4; ++i, ++pos_) {
            const char h = Peek();
            const int d = h >= '0' && h <= '9'   ? h - '0'
                          : h >= 'a' && h <= 'f' ? h - 'a' + 10
                          : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                                 : -1;
            if (d < 0) return Fail("a \\u escape without four hex digits", error);
            code = code * 16 + static_cast<unsigned>(d);
          }
          if (code >= 0xd800 && code < 0xe000) return Fail("a surrogate \\u escape", error);
          if (code < 0x80) {
            out->text += static_cast<char>(code);
          } else if (code < 0x800) {
            out->text += static_cast<char>(0xc0 | code >> 6);
            out->text += static_cast<char>(0x80 | (code & 0x3f));
          } else {
            out->text += static_cast<char>(0xe0 | code >> 12);
            out->text += static_cast<char>(0x80 | (code >> 6 & 0x3f));
            out->text += static_cast<char>(0x80 | (code & 0x3f));
          }
          break;
        }
        default: --pos_; return Fail("an unknown escape in a string", error);
      }
    }
  }

  const std::string& s_;
  size_t pos_ = 0;
};

// Fills a record from the parsed fields, each field by its kind.
class JsonReader : public RecordFieldVisitor {
 public:
  JsonReader(std::vector<std::pair<std::string, JsonItem>>& fields, bool partial)
      : fields_(fields), partial_(partial), used_(fields.size(), false) {}

  bool Fills() const override { return true; }
  void Refuse(const char* name, const std::string& why) override {
    // Partial lines: a derived field the line does not hold is not checked.
    for (const std::string& a : absent_)
      if (a == name) return;
    Error(std::string(name) + ": " + why);
  }

  void Number(const char* name, double& value, bool* present) override {
    const JsonItem* item = Find(name, present);
    if (!item) {
      if (partial_ && !present) value = std::numeric_limits<double>::quiet_NaN();
      return;
    }
    if (!ToNumber(name, *item, &value)) return;
  }
  void Count(const char* name, uint64_t& value) override {
    const JsonItem* item = Find(name, nullptr);
    if (item) ToUnsigned(name, *item, &value);
  }
  void SmallCount(const char* name, int& value) override {
    const JsonItem* item = Find(name, nullptr);
    if (!item) return;
    int64_t x = 0;
    if (ToSigned(name, *item, &x)) {
      if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
        Error(std::string(name) + ": out of range");
      else value = static_cast<int>(x);
    }
  }
  void OptionalCount(const char* name, int& value, bool* present) override {
    const JsonItem* item = Find(name, present);
    if (!item) return;
    int64_t x = 0;
    if (ToSigned(name, *item, &x)) {
      if (x < 0 || x > std::numeric_limits<int>::max()) Error(std::string(name) + ": out of range");
      else value = static_cast<int>(x);
    }
  }
  void IntegerOrNull(const char* name, int64_t& value) override { OrNull(name, value); }
  void TimeOrNull(const char* name, int64_t& ns) override { OrNull(name, ns); }
  void Flag(const char* name, bool& value) override {
    const JsonItem* item = Find(name, nullptr);
    if (!item) return;
    if (item->kind != JsonItem::kBool) return Error(std::string(name) + ": not true or false");
    value = item->flag;
  }
  void Text(const char* name, std::string& value, bool* present) override {
    const JsonItem* item = Find(name, present);
    if (!item) return;
    if (item->kind != JsonItem::kString) return Error(std::string(name) + ": not a string");
    value = item->text;
  }
  void Names(const char* name, std::vector<std::string>& value) override {
    const JsonItem* item = Find(name, nullptr);
    if (!item) return;
    if (item->kind != JsonItem::kArray) return Error(std::string(name) + ": not an array");
    value.clear();
    for (const JsonItem& i : item->items) {
      if (i.kind != JsonItem::kString)
        return Error(std::string(name) + ": not a string at offset " + std::to_string(i.offset));
      value.push_back(i.text);
    }
  }
  void BoxField(const char* name, Box& b) override {
    const JsonItem* item = Find(name, nullptr);
    if (!item) return;
    if (item->kind != JsonItem::kArray || item->items.size() != 6)
      return Error(std::string(name) + ": not an array of 6 numbers");
    double* bounds[6] = {&b.x_l, &b.x_u, &b.y_l, &b.y_u, &b.z_l, &b.z_u};
    for (int i = 0; i < 6; ++i)
      if (!ToNumber(name, item->items[i], bounds[i])) return;
  }
  void SetList(const char* name, std::vector<uint64_t>& value, bool* present) override {
    const JsonItem* item = Find(name, present);
    if (!item) return;
    if (item->kind != JsonItem::kArray) return Error(std::string(name) + ": not an array");
    value.clear();
    for (const JsonItem& i : item->items) {
      uint64_t x = 0;
      if (!ToUnsigned(name, i, &x)) return;
      value.push_back(x);
    }
  }

  // After the visit: every key was a field, or why not.
  bool Done(std::string* error) {
    for (size_t i = 0; i < fields_.size() && error_.empty() && !partial_; ++i)
      if (!used_[i]) Error("\"" + fields_[i].first + "\": not a field of the record");
    *error = error_;
    return error_.empty();
  }

 private:
  void Error(const std::string& what) {
    if (error_.empty()) error_ = what;
  }

  // The value of `name`; a required field that is absent is an error unless
  // partial. *present (optional fields) says whether the line holds it.
  const JsonItem* Find(const char* name, bool* present) {
    const JsonItem* found = nullptr;
    for (size_t i = 0; i < fields_.size(); ++i) {
      if (fields_[i].first != name) continue;
      if (found) {
        Error(std::string(name) + ": twice");
        return nullptr;
      }
      found = &fields_[i].second;
      used_[i] = true;
    }
    if (present) *present = found != nullptr;
    if (!found && !present) {
      if (partial_) absent_.push_back(name);
      else Error(std::string(name) + ": missing");
    }
    return found;
  }

  bool ToNumber(const char* name, const JsonItem& item, double* out) {
    if (item.kind == JsonItem::kNull) {
      *out = std::numeric_limits<double>::quiet_NaN();
      return true;
    }
    if (item.kind != JsonItem::kNumber) {
      Error(std::string(name) + ": not a number");
      return false;
    }
    const double x = std::strtod(item.text.c_str(), nullptr);
    if (!std::isfinite(x)) {
      Error(std::string(name) + ": " + item.text + " is out of range");
      return false;
    }
    *out = x;
    return true;
  }
  bool ToUnsigned(const char* name, const JsonItem& item, uint64_t* out) {
    if (item.kind != JsonItem::kNumber ||
        item.text.find_first_not_of("0123456789") != std::string::npos) {
      Error(std::string(name) + ": not a count");
      return false;
    }
    errno = 0;
    const unsigned long long x = std::strtoull(item.text.c_str(), nullptr, 10);
    if (errno == ERANGE) {
      Error(std::string(name) + ": " + item.text + " is out of range");
      return false;
    }
    *out = x;
    return true;
  }
  bool ToSigned(const char* name, const JsonItem& item, int64_t* out) {
    if (item.kind != JsonItem::kNumber ||
        item.text.find_first_not_of("-0123456789") != std::string::npos) {
      Error(std::string(name) + ": not an integer");
      return false;
    }
    errno = 0;
    const long long x = std::strtoll(item.text.c_str(), nullptr, 10);
    if (errno == ERANGE) {
      Error(std::string(name) + ": " + item.text + " is out of range");
      return false;
    }
    *out = x;
    return true;
  }
  void OrNull(const char* name, int64_t& value) {
    const JsonItem* item = Find(name, nullptr);
    if (!item) {
      if (partial_) value = -1;
      return;
    }
    if (item->kind == JsonItem::kNull) {
      value = -1;
      return;
    }
    uint64_t x = 0;
    if (!ToUnsigned(name, *item, &x)) return;
    if (x > static_cast<uint64_t>(std::numeric_limits<int64_t>::max()))
      return Error(std::string(name) + ": " + item->text + " is out of range");
    value = static_cast<int64_t>(x);
  }

  std::vector<std::pair<std::string, JsonItem>>& fields_;
  const bool partial_;
  std::vector<bool> used_;
  std::vector<std::string> absent_;
  std::string error_;
};

}  // namespace

void VisitFields(const MeasurementRecord& r, RecordFieldVisitor& v) { Visit(r, v); }

std::string FormatUtc(int64_t unix_us) {
  // Days from the civil date (H. Hinnant's algorithm), so that no time
  // zone or locale of the host takes part.
  constexpr int64_t kMin = -62167219200LL * 1000000;           // 0000-01-01T00:00:00Z
  constexpr int64_t kMax = 253402300799LL * 1000000 + 999999;  // 9999-12-31T23:59:59.999999Z
  unix_us = std::min(std::max(unix_us, kMin), kMax);
  int64_t seconds = unix_us / 1000000, micro = unix_us % 1000000;
  if (micro < 0) micro += 1000000, seconds -= 1;
  int64_t days = seconds / 86400, second_of_day = seconds % 86400;
  if (second_of_day < 0) second_of_day += 86400, days -= 1;
  days += 719468;
  const int64_t era = (days >= 0 ? days : days - 146096) / 146097;
  const int64_t doe = days - era * 146097;
  const int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const int64_t mp = (5 * doy + 2) / 153;
  const int64_t day = doy - (153 * mp + 2) / 5 + 1;
  const int64_t month = mp < 10 ? mp + 3 : mp - 9;
  const int64_t year = yoe + era * 400 + (month <= 2);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%06dZ", static_cast<int>(year),
                static_cast<int>(month), static_cast<int>(day),
                static_cast<int>(second_of_day / 3600), static_cast<int>(second_of_day / 60 % 60),
                static_cast<int>(second_of_day % 60), static_cast<int>(micro));
  return buf;
}

std::string RecordId(const MeasurementRecord& r, uint64_t n) {
  return r.lane + "/" + r.utc + "/" + std::to_string(r.set_index) + "/" + std::to_string(n);
}

void AssignRecordIds(std::vector<MeasurementRecord>* records) {
  for (size_t i = 0; i < records->size(); ++i) {
    MeasurementRecord& r = (*records)[i];
    uint64_t n = 0;
    if (r.object_id >= 0) {
      n = static_cast<uint64_t>(r.object_id);
    } else {
      for (size_t j = 0; j < i; ++j)
        if ((*records)[j].object_id < 0 && (*records)[j].set_index == r.set_index) ++n;
    }
    r.id = RecordId(r, n);
  }
}

std::string MeasurementRecord::ToJson() const {
  JsonWriter writer;
  VisitFields(*this, writer);
  return writer.Line();
}

bool RecordFromJson(const std::string& line, MeasurementRecord* out, std::string* error,
                    RecordJson mode) {
  std::string why;
  std::vector<std::pair<std::string, JsonItem>> fields;
  MeasurementRecord r;
  JsonParser parser(line);
  bool ok = parser.Object(&fields, &why);
  if (ok) {
    JsonReader reader(fields, mode == RecordJson::kPartial);
    Visit(r, reader);
    ok = reader.Done(&why);
  }
  if (!ok) {
    if (error) *error = why;
    return false;
  }
  *out = std::move(r);
  return true;
}

}  // namespace mcv
