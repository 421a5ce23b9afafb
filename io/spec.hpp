#pragma once
// Input files that are not cases (slip section files, layer tables), read through one checked view:
// every key checked against the list its reader allows, each value read by type, the file, the key
// path and the line in every error (InputError, exit 2). Only io parses TOML; the commands and
// modules take these views or typed specs built from them.
#include <toml++/toml.h>

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/vec2.hpp"


namespace ryudo::io {

class SpecTable {
 public:
  // "<path>.<key> (line N)" ("<key> (line N)" at the top), without the line when the key is absent
  std::string where(const std::string& key) const;
  const std::string& file() const { return *file_; }
  const std::string& path() const { return path_; }  // "" at the top, "layers[2]", "search"
  bool has(const std::string& key) const;
  std::vector<std::string> keys() const;
  // Refuses a key not in `allowed`: "unknown key", expected `expected` (default "one of <the list>").
  void allow(const std::set<std::string>& allowed, const std::string& expected = "") const;
  std::optional<double> num(const std::string& key) const;  // absent: nullopt; not a number: InputError
  double num(const std::string& key, double fallback) const;
  std::optional<std::string> str(const std::string& key) const;
  std::vector<Vec2> points(const std::string& key) const;  // [[x, y], ...]; absent: empty
  std::vector<std::string> strs(const std::string& key) const;
  std::vector<double> nums(const std::string& key) const;      // [1.0, 2] ...; absent: empty
  std::vector<long long> ints(const std::string& key) const;   // [1, 2, ...] (integers only); absent: empty
  std::optional<long long> integer(const std::string& key) const;  // absent: nullopt; not an integer: InputError
  std::optional<bool> flag(const std::string& key) const;      // absent: nullopt; not true/false: InputError
  int line(const std::string& key) const;                      // 0 when absent
  std::vector<SpecTable> tables(const std::string& key) const;  // an array of tables; absent: empty
  std::optional<SpecTable> table(const std::string& key) const;

 private:
  friend SpecTable parse_spec(const std::string&, const std::string&, const std::string&);
  std::shared_ptr<const toml::table> root_;
  const toml::table* t_ = nullptr;
  std::shared_ptr<const std::string> file_;
  std::string path_;
  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
};

// Parses TOML text; a syntax error names the file and line, expected `what` (e.g. "a TOML section file").
SpecTable parse_spec(const std::string& text, const std::string& file, const std::string& what);
SpecTable read_spec(const std::filesystem::path& path, const std::string& what);

// A TOML text as dotted key = value lines (value in TOML's own spelling), for comparing two
// resolved cases key by key (`ryudo run --from`).
std::map<std::string, std::string> flatten_toml(const std::string& text, const std::string& file);
// A TOML file as dotted key = value lines, strings as their text (no quotes), other values in TOML's own
// spelling (`ryudo compare` groups runs by their resolved.toml); a syntax error names the file and the line,
// expected `what`.
std::map<std::string, std::string> read_flat_toml(const std::filesystem::path& path, const std::string& what);

}  // namespace ryudo::io
