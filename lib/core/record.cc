#include "core/record.h"

#include <cmath>
#include <cstdio>
#include <sstream>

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

void List(std::ostringstream& out, const std::vector<std::string>& items) {
  out << '[';
  for (size_t i = 0; i < items.size(); ++i) out << (i ? "," : "") << JsonString(items[i]);
  out << ']';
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

std::string MeasurementRecord::ToJson() const {
  const Box& b = estimate.box;
  std::ostringstream out;
  out << "{\"volume\":" << Number(volume_cm3()) << ",\"stderr\":" << Number(stderr_cm3())
      << ",\"raw-volume\":" << Number(raw_volume_cm3())
      << ",\"adjustment\":" << Number(estimate.adjustment) << ",\"points\":" << estimate.points
      << ",\"hits\":" << estimate.hits << ",\"hit-fraction\":" << Number(estimate.hit_fraction())
      << ",\"box\":[" << Number(b.x_l) << ',' << Number(b.x_u) << ',' << Number(b.y_l) << ','
      << Number(b.y_u) << ',' << Number(b.z_l) << ',' << Number(b.z_u) << ']'
      << ",\"box-volume\":" << Number(box_volume_cm3()) << ",\"views\":" << views
      << ",\"complete\":" << (complete ? "true" : "false") << ",\"object-id\":";
  if (object_id >= 0)
    out << object_id;
  else
    out << "null";
  out << ",\"set\":" << set_index << ",\"pts\":";
  if (pts_ns >= 0)
    out << pts_ns;
  else
    out << "null";
  out << ",\"running-time\":";
  if (running_time_ns >= 0)
    out << running_time_ns;
  else
    out << "null";
  if (has_mass()) out << ",\"mass\":" << Number(mass_g());
  out << ",\"sampler\":" << JsonString(sampler) << ",\"bounds\":" << JsonString(bounds)
      << ",\"missing\":";
  List(out, missing);
  out << ",\"incomplete-views\":";
  List(out, incomplete_views);
  out << ",\"shared-views\":";
  List(out, shared_views);
  out << ",\"inconsistent-views\":";
  List(out, inconsistent_views);
  if (!sets.empty()) {
    out << ",\"sets\":[";
    for (size_t i = 0; i < sets.size(); ++i) out << (i ? "," : "") << sets[i];
    out << ']';
  }
  if (spread_mm3 >= 0) out << ",\"spread\":" << Number(spread_mm3 / 1000.0);
  if (!note.empty()) out << ",\"note\":" << JsonString(note);
  out << '}';
  return out.str();
}

}  // namespace mcv
