#pragma once
// A small writer for flat JSON objects (summary.json): keys in insertion order, numbers, strings,
// booleans; non-finite numbers are written as null.
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace ryudo::io {

class JsonObject {
 public:
  using Value = std::variant<double, long long, bool, std::string, std::nullptr_t>;
  void set(const std::string& key, double v) { put(key, v); }
  void set(const std::string& key, int v) { put(key, static_cast<long long>(v)); }
  void set(const std::string& key, long v) { put(key, static_cast<long long>(v)); }
  void set(const std::string& key, long long v) { put(key, v); }
  void set(const std::string& key, unsigned long v) { put(key, static_cast<long long>(v)); }
  void set(const std::string& key, bool v) { put(key, v); }
  void set(const std::string& key, const char* v) { put(key, std::string(v)); }
  void set(const std::string& key, const std::string& v) { put(key, v); }
  void set_null(const std::string& key) { put(key, nullptr); }
  std::string dump() const;
  const std::vector<std::pair<std::string, Value>>& items() const { return items_; }

 private:
  void put(const std::string& key, Value v);
  std::vector<std::pair<std::string, Value>> items_;
};

std::string json_escape(const std::string& s);

}  // namespace ryudo::io
