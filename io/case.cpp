#include "io/case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/case_checks.hpp"
#include "io/geometry.hpp"
#include "io/paths.hpp"

namespace ryudo::io {

const char* to_string(KeyType t) {
  switch (t) {
    case KeyType::String: return "string";
    case KeyType::Int: return "integer";
    case KeyType::Float: return "number";
    case KeyType::Bool: return "boolean";
    case KeyType::FloatArray: return "array of numbers";
    case KeyType::PointArray: return "array of [x, y]";
    case KeyType::StringArray: return "array of strings";
    case KeyType::Table: return "table";
  }
  return "?";
}

namespace {

std::vector<std::string> split(const std::string& key) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : key) {
    if (c == '.') { out.push_back(cur); cur.clear(); } else cur += c;
  }
  out.push_back(cur);
  return out;
}

std::string join(const std::vector<std::string>& s, size_t n) {
  std::string out;
  for (size_t i = 0; i < n && i < s.size(); ++i) out += (i ? "." : "") + s[i];
  return out;
}

// Does a schema path (with '*' segments) match the concrete segments (full match or prefix)?
bool match(const std::vector<std::string>& pattern, const std::vector<std::string>& segs, bool prefix) {
  if (prefix ? segs.size() > pattern.size() : segs.size() != pattern.size()) return false;
  for (size_t i = 0; i < segs.size(); ++i)
    if (pattern[i] != "*" && pattern[i] != segs[i]) return false;
  return true;
}

const KeySpec* find_spec(const std::vector<std::string>& segs) {
  for (const auto& k : case_schema())
    if (match(split(k.path), segs, false)) return &k;
  return nullptr;
}

bool is_table_prefix(const std::vector<std::string>& segs) {
  for (const auto& k : case_schema()) {
    auto p = split(k.path);
    if (p.size() > segs.size() && match(p, segs, true)) return true;
  }
  return false;
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> d(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t prev = d[0];
    d[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t t = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (std::tolower(a[i - 1]) != std::tolower(b[j - 1]))});
      prev = t;
    }
  }
  return d[b.size()];
}

std::string line_of(const toml::node& n) {
  const auto& s = n.source();
  return s.begin.line > 0 ? fmt::format(" (line {})", s.begin.line) : std::string();
}

std::string show(const toml::node& n) {
  std::ostringstream ss;
  if (n.is_string()) ss << '"' << *n.value<std::string>() << '"';
  else if (n.is_table()) ss << "a table";
  else if (n.is_array()) ss << "an array";
  else if (n.is_integer()) ss << *n.value<int64_t>();
  else if (n.is_floating_point()) ss << *n.value<double>();
  else if (n.is_boolean()) ss << (*n.value<bool>() ? "true" : "false");
  else ss << "a value";
  return ss.str();
}

std::string fmt_num(double v) { return fmt::format("{:g}", v); }

// "--set k=v" that set `key` (or a table above it), or "" when the key comes from the file.
std::string override_of(const std::vector<std::string>& overrides, const std::string& key) {
  for (auto it = overrides.rbegin(); it != overrides.rend(); ++it) {
    const std::string k = it->substr(0, it->find('='));
    if (key == k || key.rfind(k + ".", 0) == 0) return *it;
  }
  return "";
}

// "key (line N)", or "key (--set k=v)" for a key set on the command line (its node's line is the
// override's own "v = ..." text, line 1, not a line of the case file).
std::string located(const std::vector<std::string>& overrides, const std::string& key, const toml::node* n) {
  const std::string o = override_of(overrides, key);
  if (!o.empty()) return key + " (--set " + o + ")";
  return key + (n ? line_of(*n) : std::string());
}

}  // namespace

std::optional<std::pair<std::string, std::string>> range_problem(const KeySpec& k, double v) {
  const std::string u = k.unit.empty() || k.unit == "-" ? "" : " " + k.unit;
  if (!std::isfinite(v)) return std::make_pair(std::string("found ") + fmt_num(v), std::string("a finite number"));
  if (v < k.min || v > k.max)
    return std::make_pair("found " + fmt_num(v) + u + ", out of range",
                          (k.max >= 1e299 ? "≥ " + fmt_num(k.min) : "within [" + fmt_num(k.min) + ", " + fmt_num(k.max) + "]") + u);
  if (v < k.plaus_min || v > k.plaus_max) {
    std::string hint = k.unit_hint.empty() ? "" : ": " + k.unit_hint;
    return std::make_pair(fmt_num(v) + u + " is implausible for this key" + hint,
                          "a value within [" + fmt_num(k.plaus_min) + ", " + fmt_num(k.plaus_max) + "]" + u);
  }
  return std::nullopt;
}

const KeySpec* find_key_spec(const std::string& key) { return find_spec(split(key)); }

namespace {

struct Validator {
  std::string file;
  const std::vector<std::string>* overrides = nullptr;

  [[noreturn]] void fail(const std::string& key, const toml::node* n, const std::string& found,
                         const std::string& expected) {
    throw InputError(file, overrides ? located(*overrides, key, n) : key + (n ? line_of(*n) : std::string()), found, expected);
  }

  void check_value(const KeySpec& k, const std::string& key, const toml::node& n) {
    auto want = [&](const std::string& what) {
      fail(key, &n, "found " + show(n), std::string(what) + (k.unit.empty() || k.unit == "-" ? "" : " in " + k.unit));
    };
    switch (k.type) {
      case KeyType::String:
        if (!n.is_string()) want("a string");
        if (!k.choices.empty()) {
          auto v = *n.value<std::string>();
          if (std::find(k.choices.begin(), k.choices.end(), v) == k.choices.end()) {
            std::string c;
            for (auto& x : k.choices) c += (c.empty() ? "" : ", ") + ("\"" + x + "\"");
            fail(key, &n, "found \"" + v + "\"", "one of " + c);
          }
        }
        break;
      case KeyType::Bool:
        if (!n.is_boolean()) want("true or false");
        break;
      case KeyType::Int:
        if (!n.is_integer()) want("an integer");
        range(k, key, n, static_cast<double>(*n.value<int64_t>()));
        break;
      case KeyType::Float: {
        if (!n.is_number()) want("a number");
        range(k, key, n, *n.value<double>());
        break;
      }
      case KeyType::FloatArray: {
        auto* a = n.as_array();
        if (!a) want("an array of numbers");
        for (size_t i = 0; i < a->size(); ++i) {
          if (!(*a)[i].is_number()) want("an array of numbers");
          if (!std::isfinite(*(*a)[i].value<double>()))
            fail(key, &n, fmt::format("element {} is {}", i, show((*a)[i])), "finite numbers");
        }
        break;
      }
      case KeyType::StringArray: {
        auto* a = n.as_array();
        if (!a) want("an array of strings");
        for (auto& e : *a)
          if (!e.is_string()) want("an array of strings");
        break;
      }
      case KeyType::PointArray: {
        auto* a = n.as_array();
        if (!a || a->empty()) want("an array of [x, y] points");
        for (auto& e : *a) {
          auto* p = e.as_array();
          if (!p || p->size() != 2 || !(*p)[0].is_number() || !(*p)[1].is_number())
            want("an array of [x, y] points");
        }
        for (size_t i = 0; i < a->size(); ++i)
          for (int j = 0; j < 2; ++j)
            if (!std::isfinite(*(*(*a)[i].as_array())[size_t(j)].value<double>()))
              fail(key, &n, fmt::format("point {} has {} = {}", i, j ? "y" : "x", show((*(*a)[i].as_array())[size_t(j)])),
                   "finite coordinates");
        break;
      }
      case KeyType::Table:
        if (!n.is_table()) want("a table");
        break;
    }
  }

  void range(const KeySpec& k, const std::string& key, const toml::node& n, double v) {
    if (!std::isfinite(v)) fail(key, &n, "found " + show(n), "a finite number");
    if (auto bad = range_problem(k, v)) fail(key, &n, bad->first, bad->second);
  }

  void walk(const toml::table& t, std::vector<std::string>& segs) {
    for (auto&& [k, v] : t) {
      segs.emplace_back(k.str());
      const std::string key = join(segs, segs.size());
      const KeySpec* spec = find_spec(segs);
      if (spec) {
        check_value(*spec, key, v);
      } else if (v.is_table() && is_table_prefix(segs)) {
        walk(*v.as_table(), segs);
      } else {
        // unknown: suggest siblings
        std::vector<std::string> sib;
        std::string best;
        size_t bestd = 1000;
        for (const auto& s : case_schema()) {
          auto p = split(s.path);
          if (p.size() < segs.size()) continue;
          std::vector<std::string> parent(segs.begin(), segs.end() - 1);
          if (!match(p, parent, true)) continue;
          const std::string& name = p[segs.size() - 1];
          if (std::find(sib.begin(), sib.end(), name) != sib.end()) continue;
          sib.push_back(name);
          size_t d = std::min(edit_distance(name, segs.back()),
                              edit_distance(name.substr(0, segs.back().size()), segs.back()));
          if (d < bestd) { bestd = d; best = name; }
        }
        std::string expected;
        if (!best.empty() && bestd <= 3) expected = "did you mean '" + best + "'? ";
        std::string list;
        for (auto& s : sib) list += (list.empty() ? "" : ", ") + s;
        if (sib.size() == 1 && sib[0] == "*")
          expected += "a table [" + join(segs, segs.size() - 1) + ".NAME] (found a value)";
        else
          expected += sib.empty() ? "no key here" : "one of: " + list;
        fail(key, &v, "unknown key", expected);
      }
      segs.pop_back();
    }
  }
};

void set_path(toml::table& t, const std::string& key, toml::node&& value, const std::string& file) {
  auto segs = split(key);
  toml::table* cur = &t;
  for (size_t i = 0; i + 1 < segs.size(); ++i) {
    auto* n = cur->get(segs[i]);
    if (!n) {
      cur->insert(segs[i], toml::table{});
      n = cur->get(segs[i]);
    }
    if (!n->is_table())
      throw InputError(file, "--set " + key, "'" + join(segs, i + 1) + "' is not a table", "a key path into a table");
    cur = n->as_table();
  }
  cur->insert_or_assign(segs.back(), std::move(value));
}

}  // namespace

CaseFile CaseFile::load(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  if (!std::filesystem::exists(path))
    throw InputError(path.string(), "", "the case file does not exist", "a case.toml file");
  if (std::filesystem::is_directory(path)) {
    auto inner = path / "case.toml";
    if (std::filesystem::exists(inner)) return load(inner, overrides);
    throw InputError(path.string(), "", "is a folder without case.toml", "a case.toml file");
  }
  return parse(read_input_file(path, "case file", std::uintmax_t(16) << 20, "a case.toml file"), path, overrides);
}

CaseFile CaseFile::parse(const std::string& text, const std::filesystem::path& path,
                         const std::vector<std::string>& overrides, bool files_carried) {
  CaseFile c;
  c.path_ = path;
  c.text_ = text;
  const std::string file = path.string();
  try {
    c.tbl_ = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, fmt::format("line {}, column {}", e.source().begin.line, e.source().begin.column),
                     std::string(e.description()), "valid TOML");
  }
  for (const auto& o : overrides) {
    auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(file, "--set " + o, "no '='", "--set key=value, e.g. --set motion.scale=2");
    const std::string key = o.substr(0, eq), val = o.substr(eq + 1);
    toml::table v;
    try {
      v = toml::parse("v = " + val);
    } catch (const toml::parse_error&) {
      v = toml::table{{"v", val}};  // a bare word is a string
    }
    set_path(c.tbl_, key, std::move(*v.get("v")), file);
    c.overrides_.push_back(o);
  }
  Validator val{file, &c.overrides_};
  std::vector<std::string> segs;
  val.walk(c.tbl_, segs);
  // required keys, per instance of every '*' table
  for (const auto& k : case_schema()) {
    if (!k.required) continue;
    auto p = split(k.path);
    auto star = std::find(p.begin(), p.end(), "*");
    if (star == p.end()) {
      if (!c.node(k.path)) val.fail(k.path, nullptr, "missing required key", k.description);
      continue;
    }
    const std::string parent = join(p, star - p.begin());
    for (const auto& name : c.table_names(parent)) {
      std::string key = parent + "." + name;
      for (auto it = star + 1; it != p.end(); ++it) key += "." + *it;
      if (!c.node(key)) val.fail(key, nullptr, "missing required key", k.description);
    }
  }
  if (c.table_names("materials").empty())
    val.fail("materials", nullptr, "no material is defined", "at least one [materials.NAME] table");
  const std::string kind = c.str("geometry.kind");
  if (kind == "box") {
    for (const char* k : {"geometry.width_m", "geometry.height_m"})
      if (!c.has(k)) val.fail(k, nullptr, "missing (geometry.kind = \"box\")", "the box size in m");
  } else if (kind == "gmsh") {
    if (!c.has("geometry.file")) val.fail("geometry.file", nullptr, "missing (geometry.kind = \"gmsh\")", "a .geo file");
    if (!files_carried) c.file("geometry.file");
  }
  if (c.str("motion.kind") == "file") {
    if (!c.has("motion.file")) val.fail("motion.file", nullptr, "missing (motion.kind = \"file\")", "an accelerogram file");
    if (!files_carried) c.file("motion.file");
  }
  for (const auto& m : c.table_names("materials")) {
    auto r = c.nums("materials." + m + ".radius_range");
    if (!r.empty() && (r.size() != 2 || !(r[0] > 0 && r[0] <= r[1])))
      c.fail("materials." + m + ".radius_range", "found an invalid range", "[lo, hi] with 0 < lo ≤ hi");
  }
  if (c.has("geometry.water_table")) {
    auto w = c.points("geometry.water_table");
    for (size_t i = 1; i < w.size(); ++i)
      if (!(w[i].x > w[i - 1].x)) c.fail("geometry.water_table", "x not increasing at point " + std::to_string(i), "x strictly increasing");
  }
  check_case(c);
  // the checks against the geometry, read here through the .geo whitelist reader (before any work);
  // a case whose files come with it (a checkpoint's) was checked when its run started, and its
  // geometry is the checkpoint's, not whatever the file on disk says now
  if (kind == "gmsh" && !files_carried) {
    Geometry g;
    try {
      g = load_geometry(c.file("geometry.file"));
    } catch (const InputError& e) {
      c.fail("geometry.file", e.what(), "");
    }
    check_case_geometry(c, g);
  } else if (kind == "box") {
    check_case_geometry(c, box_geometry(c.num("geometry.width_m"), c.num("geometry.height_m")));
  }
  return c;
}

const toml::node* CaseFile::node(const std::string& key) const {
  return tbl_.at_path(key).node();
}

bool CaseFile::has(const std::string& key) const { return node(key) != nullptr; }

std::string CaseFile::overridden(const std::string& key) const { return override_of(overrides_, key); }

int CaseFile::line(const std::string& key) const {
  const toml::node* n = node(key);
  return n && override_of(overrides_, key).empty() ? static_cast<int>(n->source().begin.line) : 0;
}

std::string CaseFile::where(const std::string& key) const {
  return path_.string() + ": " + located(overrides_, key, node(key));
}

void CaseFile::fail(const std::string& key, const std::string& found, const std::string& expected) const {
  throw InputError(path_.string(), located(overrides_, key, node(key)), found, expected);
}

static const KeySpec* spec_for(const std::string& key) { return find_spec(split(key)); }

double CaseFile::num(const std::string& key) const {
  if (auto* n = node(key)) return *n->value<double>();
  const KeySpec* s = spec_for(key);
  if (s) {
    try {
      size_t pos = 0;
      double v = std::stod(s->default_text, &pos);
      if (pos == s->default_text.size()) return v;
    } catch (...) {
    }
  }
  fail(key, "missing key", s ? s->description + (s->unit.empty() ? "" : " [" + s->unit + "]") : "a number");
}

double CaseFile::num(const std::string& key, double fallback) const {
  if (auto* n = node(key)) return *n->value<double>();
  return fallback;
}

long CaseFile::integer(const std::string& key) const { return static_cast<long>(std::llround(num(key))); }

bool CaseFile::flag(const std::string& key) const {
  if (auto* n = node(key)) return *n->value<bool>();
  const KeySpec* s = spec_for(key);
  if (s && (s->default_text == "true" || s->default_text == "false")) return s->default_text == "true";
  fail(key, "missing key", "true or false");
}

std::string CaseFile::str(const std::string& key) const {
  if (auto* n = node(key)) return *n->value<std::string>();
  const KeySpec* s = spec_for(key);
  if (s && s->type == KeyType::String && !s->default_text.empty() &&
      (s->choices.empty() || std::find(s->choices.begin(), s->choices.end(), s->default_text) != s->choices.end()))
    return s->default_text;
  if (s && !s->required) return "";
  fail(key, "missing key", s ? s->description : "a string");
}

std::vector<double> CaseFile::nums(const std::string& key) const {
  std::vector<double> out;
  if (auto* n = node(key)) {
    for (auto& e : *n->as_array()) out.push_back(*e.value<double>());
    return out;
  }
  const KeySpec* s = spec_for(key);
  if (s && s->default_text.size() > 1 && s->default_text.front() == '[') {
    auto t = toml::parse("v = " + s->default_text);
    for (auto& e : *t["v"].as_array()) out.push_back(*e.value<double>());
  }
  return out;
}

std::vector<Vec2> CaseFile::points(const std::string& key) const {
  std::vector<Vec2> out;
  if (auto* n = node(key))
    for (auto& e : *n->as_array()) {
      auto& p = *e.as_array();
      out.push_back({*p[0].value<double>(), *p[1].value<double>()});
    }
  return out;
}

std::vector<std::string> CaseFile::strs(const std::string& key) const {
  std::vector<std::string> out;
  if (auto* n = node(key))
    for (auto& e : *n->as_array()) out.push_back(*e.value<std::string>());
  return out;
}

std::vector<std::string> CaseFile::table_names(const std::string& key) const {
  std::vector<std::pair<size_t, std::string>> v;
  if (auto* n = node(key); n && n->is_table())
    for (auto&& [k, x] : *n->as_table())
      if (x.is_table()) v.emplace_back(x.source().begin.line, std::string(k.str()));
  std::stable_sort(v.begin(), v.end());
  std::vector<std::string> out;
  for (auto& p : v) out.push_back(p.second);
  return out;
}

std::filesystem::path CaseFile::file(const std::string& key) const {
  const std::string text = str(key);
  std::filesystem::path p;
  try {
    p = resolve_path(text, dir());
  } catch (const InputError& e) {
    fail(key, "'" + text + "' needs the shared data folder: " + e.what(), "RYUDO_SHARED set to the shared folder");
  }
  if (!std::filesystem::exists(p)) fail(key, "file '" + p.string() + "' does not exist", "an existing file");
  return p;
}

std::string CaseFile::name() const {
  if (has("run.name")) return str("run.name");
  auto d = std::filesystem::absolute(path_).parent_path().filename().string();
  return d.empty() ? "case" : d;
}

std::string CaseFile::resolved_toml() const {
  toml::table t = tbl_;
  auto fill = [&](const std::string& key, const KeySpec& s) {
    if (t.at_path(key).node()) return;
    const std::string& d = s.default_text;
    toml::table v;
    try {
      v = toml::parse("v = " + d);
    } catch (const toml::parse_error&) {
      if (s.type != KeyType::String || d.empty()) return;
      if (!s.choices.empty() && std::find(s.choices.begin(), s.choices.end(), d) == s.choices.end()) return;
      v = toml::table{{"v", d}};
    }
    set_path(t, key, std::move(*v.get("v")), path_.string());
  };
  for (const auto& s : case_schema()) {
    auto p = split(s.path);
    auto star = std::find(p.begin(), p.end(), "*");
    if (star == p.end()) {
      if (p.size() > 1 && !has(join(p, p.size() - 1)) && p[0] != "stages" && p[0] != "run" && p[0] != "outputs") continue;
      fill(s.path, s);
    } else {
      const std::string parent = join(p, star - p.begin());
      for (const auto& name : table_names(parent)) {
        std::string key = parent + "." + name;
        for (auto it = star + 1; it != p.end(); ++it) key += "." + *it;
        fill(key, s);
      }
    }
  }
  std::ostringstream ss;
  ss << "# resolved case: every default filled in\n# source: " << path_.string() << '\n';
  for (auto& o : overrides_) ss << "# override: --set " << o << '\n';
  ss << t << '\n';
  return ss.str();
}

std::string schema_markdown() {
  std::ostringstream ss;
  ss << "| key | type | unit | range | default | description |\n|---|---|---|---|---|---|\n";
  for (const auto& k : case_schema()) {
    std::string range;
    if (k.type == KeyType::Float || k.type == KeyType::Int) {
      range = k.max >= 1e299 ? "≥ " + fmt_num(k.min) : "[" + fmt_num(k.min) + ", " + fmt_num(k.max) + "]";
      if (k.plaus_min > -1e299 || k.plaus_max < 1e299)
        range += "; plausible [" + fmt_num(k.plaus_min) + ", " + (k.plaus_max >= 1e299 ? "∞" : fmt_num(k.plaus_max)) + "]";
    } else if (!k.choices.empty()) {
      for (auto& c : k.choices) range += (range.empty() ? "" : ", ") + ("`" + c + "`");
    }
    ss << "| `" << k.path << "` | " << to_string(k.type) << " | " << (k.unit.empty() ? "" : k.unit) << " | "
       << range << " | " << (k.required ? "**required**" : k.default_text) << " | " << k.description << " |\n";
  }
  return ss.str();
}

}  // namespace ryudo::io
