#pragma once
// Case files (TOML, schema = 1): one table of every accepted key with its type, unit, range and
// default (`case_schema()`), a validator that refuses unknown keys and names the file, key and line,
// and a CaseFile with typed getters that fall back to the schema defaults.
//
// Key paths: dotted; `*` stands for a user-named sub-table (materials.*.law), `[]` for an array of
// tables (piles[].E_Pa). docs/case-format.md holds the same table (a test compares them).
#include <toml++/toml.h>

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/vec2.hpp"

namespace ryudo::io {

enum class KeyType { String, Int, Float, Bool, FloatArray, PointArray, StringArray, Table };
const char* to_string(KeyType t);

struct KeySpec {
  std::string path;         // e.g. "materials.*.G_Pa"
  KeyType type;
  std::string unit;         // SI unit, "deg", "-" or ""
  double min = -1e300;      // hard range: outside is an error
  double max = 1e300;
  double plaus_min = -1e300;  // plausible range: outside is an error with a unit hint
  double plaus_max = 1e300;
  std::string unit_hint;    // e.g. "given in kPa?" when below plaus_min
  bool required = false;
  std::string default_text; // as shown in the docs ("" = no default / optional)
  std::vector<std::string> choices;  // allowed strings
  std::string description;
};

const std::vector<KeySpec>& case_schema();
// The schema row of a concrete key path ("materials.sand.alpha" → materials.*.alpha), or nullptr.
const KeySpec* find_key_spec(const std::string& key);
// A finite number against the row's hard and plausible ranges: nullopt when it passes, else the
// (found, expected) pair of the error message the case validator gives for it.
std::optional<std::pair<std::string, std::string>> range_problem(const KeySpec& k, double v);
// The schema as a Markdown table (docs/case-format.md holds it between markers).
std::string schema_markdown();

class CaseFile {
 public:
  // Parses and validates; throws InputError naming file, key, line, found and expected.
  static CaseFile load(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});
  // `files_carried`: the geometry and motion files come with the text (a checkpoint's case, see
  // coupling::RunInputs), so their existence on disk is not required.
  static CaseFile parse(const std::string& text, const std::filesystem::path& path,
                        const std::vector<std::string>& overrides = {}, bool files_carried = false);

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path dir() const { return path_.parent_path(); }
  std::string name() const;  // run.name, else the case folder's name

  bool has(const std::string& key) const;
  // The "--set k=v" that set `key` (or a table above it), "" when the key comes from the file.
  std::string overridden(const std::string& key) const;
  // The key's line in the case file (0: absent, or set by --set).
  int line(const std::string& key) const;
  double num(const std::string& key) const;           // Float or Int, default from schema
  double num(const std::string& key, double fallback) const;
  long integer(const std::string& key) const;
  bool flag(const std::string& key) const;
  std::string str(const std::string& key) const;
  std::vector<double> nums(const std::string& key) const;
  std::vector<Vec2> points(const std::string& key) const;
  std::vector<std::string> strs(const std::string& key) const;
  // Names of the sub-tables of a table (e.g. "materials"), in file order.
  std::vector<std::string> table_names(const std::string& key) const;
  // A path from the case, resolved (${RYUDO_SHARED}, relative to the case folder); must exist.
  std::filesystem::path file(const std::string& key) const;
  // "<file>: <key> (line N)" for messages about a key.
  std::string where(const std::string& key) const;
  [[noreturn]] void fail(const std::string& key, const std::string& found, const std::string& expected) const;

  // The case with every default filled in and the overrides applied, as TOML text.
  std::string resolved_toml() const;
  const std::vector<std::string>& overrides() const { return overrides_; }
  const toml::table& table() const { return tbl_; }
  // The case text as read (before the overrides): checkpoints carry it, so a run and its resumes
  // use only the case they started with, never the file as it is on disk later.
  const std::string& text() const { return text_; }

 private:
  std::filesystem::path path_;
  toml::table tbl_;
  std::vector<std::string> overrides_;
  std::string text_;
  const toml::node* node(const std::string& key) const;
};

}  // namespace ryudo::io
