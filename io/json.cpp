#include "io/json.hpp"

#include <fmt/format.h>

#include <cmath>

namespace ryudo::io {

void JsonObject::put(const std::string& key, Value v) {
  for (auto& kv : items_)
    if (kv.first == key) { kv.second = std::move(v); return; }
  items_.emplace_back(key, std::move(v));
}

std::string json_escape(const std::string& s) {
  std::string o = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      default:
        if (c < 0x20) o += fmt::format("\\u{:04x}", c); else o += static_cast<char>(c);
    }
  }
  return o + "\"";
}

std::string JsonObject::dump() const {
  std::string s = "{\n";
  for (size_t i = 0; i < items_.size(); ++i) {
    const auto& [k, v] = items_[i];
    s += "  " + json_escape(k) + ": ";
    if (auto* d = std::get_if<double>(&v)) s += std::isfinite(*d) ? fmt::format("{:.10g}", *d) : "null";
    else if (auto* l = std::get_if<long long>(&v)) s += std::to_string(*l);
    else if (auto* b = std::get_if<bool>(&v)) s += *b ? "true" : "false";
    else if (auto* t = std::get_if<std::string>(&v)) s += json_escape(*t);
    else s += "null";
    s += i + 1 < items_.size() ? ",\n" : "\n";
  }
  return s + "}\n";
}

}  // namespace ryudo::io
