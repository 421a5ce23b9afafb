#include "io/sweep.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <set>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/case.hpp"
#include "io/json.hpp"
#include "io/paths.hpp"

namespace ryudo::io {
namespace fs = std::filesystem;

bool branch_may_differ(const std::string& k) {
  for (const char* p : {"run.name", "run.threads", "run.parallel_min_discs", "motion.", "stages.shake.", "stages.load.", "outputs.",
                        "piles", "modifiers"})
    if (k.rfind(p, 0) == 0) return true;
  return false;
}

std::map<std::string, std::string> flatten_case(const CaseFile& cs) {
  std::map<std::string, std::string> out;
  const toml::table t = toml::parse(cs.resolved_toml());
  std::function<void(const toml::table&, const std::string&)> walk = [&](const toml::table& tb, const std::string& pre) {
    for (const auto& [k, v] : tb) {
      const std::string key = pre.empty() ? std::string(k.str()) : pre + "." + std::string(k.str());
      if (const auto* sub = v.as_table()) {
        walk(*sub, key);
      } else if (const auto* s = v.as_string()) {
        out[key] = s->get();
      } else {
        std::ostringstream ss;
        v.visit([&](const auto& n) { ss << n; });
        out[key] = ss.str();
      }
    }
  };
  walk(t, "");
  return out;
}

namespace {

struct Hasher {
  std::uint64_t a = 1469598103934665603ull, b = 0x84222325cbf29ce4ull;
  void add(std::string_view s) {
    for (unsigned char c : s) {
      a = (a ^ c) * 1099511628211ull;
      b = (b ^ c) * 0x100000001b3ull;
      b ^= b >> 29;
    }
    // a separator, so that ("ab","c") and ("a","bc") differ
    a = (a ^ 0xffu) * 1099511628211ull;
    b = (b ^ 0xfeu) * 0x100000001b3ull;
  }
  std::string hex() const { return fmt::format("{:016x}{:016x}", a, b); }
};

bool names_file(const std::string& key) {
  const auto dot = key.rfind('.');
  const std::string last = dot == std::string::npos ? key : key.substr(dot + 1);
  return last == "file" || (last.size() > 5 && last.compare(last.size() - 5, 5, "_file") == 0);
}

}  // namespace

std::string case_hash(const CaseFile& cs, const std::string& resolved_text, bool only_settle) {
  Hasher h;
  const auto flat = flatten_case(cs);
  if (only_settle) {
    for (const auto& [k, v] : flat)
      if (!branch_may_differ(k)) {
        h.add(k);
        h.add(v);
      }
  } else {
    h.add(resolved_text);
  }
  for (const auto& [k, v] : flat) {
    if (!names_file(k) || v.empty() || (only_settle && branch_may_differ(k))) continue;
    fs::path p;
    try {
      p = resolve_path(v, cs.dir());
    } catch (const InputError& e) {
      cs.fail(k, e.what(), "RYUDO_SHARED set to the shared folder");
    }
    if (!fs::is_regular_file(p)) cs.fail(k, "file '" + p.string() + "' does not exist", "an existing file");
    h.add(k);
    h.add(read_file(p));
  }
  return h.hex();
}

std::string file_hash(const fs::path& path) {
  Hasher h;
  h.add(read_file(path));
  return h.hex();
}

std::string text_hash(const std::string& text) {
  Hasher h;
  h.add(text);
  return h.hex();
}

// ---- flat JSON ---------------------------------------------------------------------------------
std::map<std::string, FlatValue> read_flat_json(const fs::path& path) {
  const std::string s = read_file(path);
  std::map<std::string, FlatValue> out;
  size_t i = 0;
  auto bad = [&](const std::string& what) -> void {
    throw InputError(path.string(), fmt::format("byte {}", i), what, "a flat JSON object as ryudo writes it");
  };
  auto ws = [&] {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  };
  auto str = [&]() -> std::string {
    if (i >= s.size() || s[i] != '"') bad("expected a string");
    ++i;
    std::string o;
    while (i < s.size() && s[i] != '"') {
      char c = s[i++];
      if (c == '\\') {
        if (i >= s.size()) bad("truncated escape");
        char e = s[i++];
        switch (e) {
          case 'n': o += '\n'; break;
          case 't': o += '\t'; break;
          case 'r': o += '\r'; break;
          case 'b': o += '\b'; break;
          case 'f': o += '\f'; break;
          case 'u': {
            if (i + 4 > s.size()) bad("truncated \\u escape");
            unsigned v = std::stoul(s.substr(i, 4), nullptr, 16);
            i += 4;
            if (v < 0x80) o += static_cast<char>(v);
            else if (v < 0x800) o += static_cast<char>(0xc0 | (v >> 6)), o += static_cast<char>(0x80 | (v & 0x3f));
            else
              o += static_cast<char>(0xe0 | (v >> 12)), o += static_cast<char>(0x80 | ((v >> 6) & 0x3f)),
                  o += static_cast<char>(0x80 | (v & 0x3f));
            break;
          }
          default: o += e;
        }
      } else {
        o += c;
      }
    }
    if (i >= s.size()) bad("unterminated string");
    ++i;
    return o;
  };
  ws();
  if (i >= s.size() || s[i] != '{') bad("expected '{'");
  ++i;
  ws();
  if (i < s.size() && s[i] == '}') return out;
  while (true) {
    ws();
    const std::string key = str();
    ws();
    if (i >= s.size() || s[i] != ':') bad("expected ':'");
    ++i;
    ws();
    if (i >= s.size()) bad("truncated");
    if (s[i] == '"') {
      out[key] = str();
    } else if (s.compare(i, 4, "true") == 0) {
      out[key] = true, i += 4;
    } else if (s.compare(i, 5, "false") == 0) {
      out[key] = false, i += 5;
    } else if (s.compare(i, 4, "null") == 0) {
      out[key] = nullptr, i += 4;
    } else {
      size_t n = 0;
      double v = 0;
      try {
        v = std::stod(s.substr(i, 40), &n);
      } catch (...) {
        bad("expected a value");
      }
      out[key] = v;
      i += n;
    }
    ws();
    if (i < s.size() && s[i] == ',') {
      ++i;
      continue;
    }
    if (i < s.size() && s[i] == '}') break;
    bad("expected ',' or '}'");
  }
  return out;
}

// ---- the sweep file ----------------------------------------------------------------------------
namespace {

std::string line_of(const toml::node& n) {
  const auto& s = n.source();
  return s.begin.line > 0 ? fmt::format(" (line {})", s.begin.line) : std::string();
}

bool safe_label(const std::string& s) {
  if (s.empty() || s.size() > 80 || s[0] == '.') return false;
  for (unsigned char c : s)
    if (!(std::isalnum(c) || c == '_' || c == '.' || c == '-' || c == '+')) return false;
  return true;
}

std::string sanitize(const std::string& s) {
  std::string o;
  for (unsigned char c : s) o += (std::isalnum(c) || c == '_' || c == '.' || c == '+') ? static_cast<char>(c) : '_';
  while (!o.empty() && o[0] == '.') o.erase(0, 1);
  if (o.size() > 40) o = o.substr(0, 40);
  return o.empty() ? "v" : o;
}

// The TOML text of a scalar value as --set takes it, and a label for it.
std::string value_text(const toml::node& n) {
  if (const auto* s = n.as_string()) return json_escape(s->get());
  std::ostringstream ss;
  n.visit([&](const auto& v) { ss << v; });
  return ss.str();
}
std::string value_label(const toml::node& n) {
  if (const auto* s = n.as_string()) return sanitize(fs::path(s->get()).stem().string());
  std::ostringstream ss;
  n.visit([&](const auto& v) { ss << v; });
  std::string t = ss.str();
  if (n.is_floating_point() && t.size() > 2 && t.compare(t.size() - 2, 2, ".0") == 0) t.resize(t.size() - 2);
  return sanitize(t);
}

struct Reader {
  fs::path file;
  std::string fname;

  [[noreturn]] void fail(const std::string& key, const toml::node* n, const std::string& found, const std::string& expected) const {
    throw InputError(fname, key + (n ? line_of(*n) : std::string()), found, expected);
  }
  void only(const toml::table& t, const std::string& pre, const std::vector<std::string>& keys) const {
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
        std::string list;
        for (auto& x : keys) list += (list.empty() ? "" : ", ") + x;
        fail(pre + key, &v, "unknown key", "one of: " + list);
      }
    }
  }
  std::string string(const toml::table& t, const std::string& pre, const std::string& k) const {
    const toml::node* n = t.get(k);
    if (!n->is_string()) fail(pre + k, n, "found a " + std::string(n->is_table() ? "table" : "non-string value"), "a string");
    return n->as_string()->get();
  }
  std::vector<std::string> strings(const toml::table& t, const std::string& pre, const std::string& k, bool nonempty) const {
    const toml::node* n = t.get(k);
    const auto* a = n->as_array();
    if (!a) fail(pre + k, n, "found a single value", "an array of strings");
    if (nonempty && a->empty()) fail(pre + k, n, "found an empty array", "at least one entry");
    std::vector<std::string> out;
    for (auto& e : *a) {
      if (!e.is_string()) fail(pre + k, n, "found a non-string entry", "an array of strings");
      out.push_back(e.as_string()->get());
    }
    return out;
  }
  void check_set(const std::string& key, const toml::node* n, const std::string& s) const {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) fail(key, n, "found \"" + s + "\" (no '=')", "key=value, as ryudo run --set takes it");
    if (s.compare(0, eq, "run.name") == 0 || s.compare(0, eq, "run.seed") == 0)
      fail(key, n, "found \"" + s + "\"", std::string("no ") + s.substr(0, eq) + " override: the sweep names its rows" +
                                             (s.compare(0, eq, "run.seed") == 0 ? " and sets run.seed from sweep.seeds" : ""));
  }
  fs::path case_path(const std::string& key, const toml::node* n, const std::string& text) const {
    fs::path p;
    try {
      p = resolve_path(text, file.parent_path());
    } catch (const InputError& e) {
      fail(key, n, "'" + text + "' needs the shared data folder: " + e.what(), "RYUDO_SHARED set to the shared folder");
    }
    if (fs::is_directory(p)) p /= "case.toml";
    p = fs::absolute(p).lexically_normal();
    if (!fs::is_regular_file(p))
      fail(key, n, "case file '" + p.string() + "' does not exist",
           "an existing case file, relative to the sweep file's folder or ${RYUDO_SHARED}/... (a layout's case: "
           "generate it first, cases/nakagawa_common/make_cases.py layout NAME ...)");
    return p;
  }
};

}  // namespace

Sweep Sweep::load(const fs::path& path) {
  Sweep sw;
  sw.file = path;
  Reader R{path, path.string()};
  if (!fs::is_regular_file(path)) R.fail("", nullptr, "the sweep file does not exist", "a sweep file (TOML, docs/sweep.md)");
  toml::table doc;
  try {
    doc = toml::parse(read_file(path), path.string());
  } catch (const toml::parse_error& e) {
    throw InputError(path.string(), fmt::format("line {}, column {}", e.source().begin.line, e.source().begin.column),
                     std::string(e.description()), "valid TOML");
  }
  R.only(doc, "", {"schema", "sweep", "axes"});
  const toml::node* sc = doc.get("schema");
  if (!sc) R.fail("schema", nullptr, "missing required key", "schema = 1");
  if (!sc->is_integer() || sc->as_integer()->get() != 1) R.fail("schema", sc, "found " + value_text(*sc), "schema = 1");
  const toml::node* swn = doc.get("sweep");
  if (!swn) R.fail("sweep", nullptr, "missing required table", "a [sweep] table with name and cases");
  if (!swn->is_table()) R.fail("sweep", swn, "found a value", "a [sweep] table");
  const toml::table& st = *swn->as_table();
  R.only(st, "sweep.", {"name", "cases", "case_labels", "set", "seeds", "t_end_s", "threads_per_run", "jobs", "reuse_settled"});
  if (!st.get("name")) R.fail("sweep.name", swn, "missing required key", "the sweep's name (its folder OUT/<name>/)");
  sw.name = R.string(st, "sweep.", "name");
  if (!safe_label(sw.name)) R.fail("sweep.name", st.get("name"), "found \"" + sw.name + "\"", "letters, digits, _ . + - only");
  if (!st.get("cases")) R.fail("sweep.cases", swn, "missing required key", "an array of one or more base case files");
  const auto cases = R.strings(st, "sweep.", "cases", true);
  std::vector<std::string> case_labels;
  if (st.get("case_labels")) {
    case_labels = R.strings(st, "sweep.", "case_labels", true);
    if (case_labels.size() != cases.size())
      R.fail("sweep.case_labels", st.get("case_labels"), fmt::format("found {} labels for {} cases", case_labels.size(), cases.size()),
             "one label per entry of sweep.cases");
  }
  if (st.get("set"))
    for (const auto& s : sw.set = R.strings(st, "sweep.", "set", false)) R.check_set("sweep.set", st.get("set"), s);
  if (const toml::node* n = st.get("seeds")) {
    const auto* a = n->as_array();
    if (!a) R.fail("sweep.seeds", n, "found a single value", "an array of packing seeds (integers), e.g. [1, 2, 3]");
    if (a->empty()) R.fail("sweep.seeds", n, "found an empty array", "at least one packing seed");
    std::set<long> seen;
    for (auto& e : *a) {
      if (!e.is_integer()) R.fail("sweep.seeds", n, "found " + value_text(e), "integer seeds");
      const long v = static_cast<long>(e.as_integer()->get());
      if (v < 0 || v > 2147483647) R.fail("sweep.seeds", n, fmt::format("found {}, out of range", v), "seeds within [0, 2147483647]");
      if (!seen.insert(v).second)
        R.fail("sweep.seeds", n, fmt::format("seed {} appears twice", v), "distinct seeds (a repeated seed repeats a run, not a sample)");
      sw.seeds.push_back(v);
    }
  }
  if (const toml::node* n = st.get("t_end_s")) {
    if (!n->is_number() || !(n->value<double>().value_or(0) > 0) || !std::isfinite(*n->value<double>()))
      R.fail("sweep.t_end_s", n, "found " + value_text(*n), "a number > 0 in s (ryudo run --t-end)");
    sw.t_end = *n->value<double>();
  }
  for (const char* k : {"threads_per_run", "jobs"})
    if (const toml::node* n = st.get(k)) {
      if (!n->is_integer() || n->as_integer()->get() < 0 || n->as_integer()->get() > 4096)
        R.fail(std::string("sweep.") + k, n, "found " + value_text(*n), "an integer within [0, 4096] (0: from the cores)");
      (std::string(k) == "jobs" ? sw.jobs : sw.threads_per_run) = static_cast<int>(n->as_integer()->get());
    }
  if (const toml::node* n = st.get("reuse_settled")) {
    if (!n->is_boolean()) R.fail("sweep.reuse_settled", n, "found " + value_text(*n), "true or false");
    sw.reuse_settled = n->as_boolean()->get();
  }

  // axes, in file order
  if (const toml::node* an = doc.get("axes")) {
    if (!an->is_table()) R.fail("axes", an, "found a value", "tables [axes.NAME]");
    std::vector<std::pair<int, std::string>> order;
    for (auto&& [k, v] : *an->as_table()) order.emplace_back(static_cast<int>(v.source().begin.line), std::string(k.str()));
    std::stable_sort(order.begin(), order.end());
    for (const auto& [line, aname] : order) {
      const std::string pre = "axes." + aname + ".";
      const toml::node* n = an->as_table()->get(aname);
      if (!n->is_table()) R.fail("axes." + aname, n, "found a value", "a table [axes." + aname + "] with key/values or variants");
      if (!safe_label(aname)) R.fail("axes." + aname, n, "axis name \"" + aname + "\"", "letters, digits, _ . + - only");
      const toml::table& at = *n->as_table();
      R.only(at, pre, {"key", "keys", "values", "labels", "variants", "branch"});
      SweepAxis ax;
      ax.name = aname;
      if (const toml::node* b = at.get("branch")) {
        if (!b->is_boolean()) R.fail(pre + "branch", b, "found " + value_text(*b), "true or false");
        ax.branch = b->as_boolean()->get();
      }
      const bool has_kv = at.get("key") || at.get("keys") || at.get("values");
      if (has_kv == static_cast<bool>(at.get("variants")))
        R.fail("axes." + aname, n, has_kv ? "both key/values and variants" : "neither key/values nor variants",
               "either key (or keys) with values, or variants = [{ label, set, case }, ...]");
      if (has_kv) {
        std::vector<std::string> keys;
        if (at.get("key") && at.get("keys")) R.fail(pre + "keys", at.get("keys"), "both key and keys", "one of them");
        if (at.get("key")) keys = {R.string(at, pre, "key")};
        else if (at.get("keys")) keys = R.strings(at, pre, "keys", true);
        else R.fail(pre + "key", n, "missing", "the case key the values go to (--set semantics), or keys = [...]");
        for (const auto& k : keys) {
          if (k.empty() || k.find('=') != std::string::npos || k.find(' ') != std::string::npos)
            R.fail(pre + "key", at.get(at.get("key") ? "key" : "keys"), "found \"" + k + "\"", "a dotted case key, e.g. motion.scale");
          R.check_set(pre + "key", at.get(at.get("key") ? "key" : "keys"), k + "=");
          if (ax.branch && !branch_may_differ(k))
            R.fail(pre + "key", at.get(at.get("key") ? "key" : "keys"), "'" + k + "' decides the settled state",
                   "on an axis with branch = true only keys `ryudo run --from` may change: run.threads, run.parallel_min_discs, "
                   "motion.*, stages.shake.*, stages.load.*, outputs.*, piles, modifiers");
        }
        const toml::node* vn = at.get("values");
        if (!vn) R.fail(pre + "values", n, "missing", "an array of values for " + keys.front());
        const auto* va = vn->as_array();
        if (!va) R.fail(pre + "values", vn, "found a single value", "an array of values");
        if (va->empty()) R.fail(pre + "values", vn, "found an empty array (an empty axis)", "at least one value");
        std::vector<std::string> labels;
        if (at.get("labels")) {
          labels = R.strings(at, pre, "labels", true);
          if (labels.size() != va->size())
            R.fail(pre + "labels", at.get("labels"), fmt::format("found {} labels for {} values", labels.size(), va->size()),
                   "one label per value");
        }
        for (size_t i = 0; i < va->size(); ++i) {
          const toml::node& e = *va->get(i);
          if (e.is_table() || e.is_array())
            R.fail(pre + "values", vn, "found a table or an array among the values", "scalar values (numbers, strings, booleans)");
          SweepVariant v;
          v.label = labels.empty() ? sanitize(aname) + value_label(e) : labels[i];
          for (const auto& k : keys) v.set.push_back(k + "=" + value_text(e));
          ax.variants.push_back(std::move(v));
        }
      } else {
        const toml::node* vn = at.get("variants");
        const auto* va = vn->as_array();
        if (!va) R.fail(pre + "variants", vn, "found a single value", "an array of tables [{ label, set, case }, ...]");
        if (va->empty()) R.fail(pre + "variants", vn, "found an empty array (an empty axis)", "at least one variant");
        for (size_t i = 0; i < va->size(); ++i) {
          const toml::node& e = *va->get(i);
          const std::string vp = fmt::format("{}variants[{}].", pre, i);
          if (!e.is_table()) R.fail(vp.substr(0, vp.size() - 1), vn, "found a value", "a table { label, set, case }");
          const toml::table& vt = *e.as_table();
          const toml::node* where = e.source().begin.line > 0 ? &e : vn;
          for (auto&& [k, x] : vt)
            if (k.str() != "label" && k.str() != "set" && k.str() != "case")
              R.fail(vp + std::string(k.str()), where, "unknown key", "one of: label, set, case");
          SweepVariant v;
          if (!vt.get("label")) R.fail(vp + "label", where, "missing", "a label (letters, digits, _ . + -): part of the run names");
          v.label = R.string(vt, vp, "label");
          if (vt.get("set"))
            for (const auto& s : v.set = R.strings(vt, vp, "set", false)) {
              R.check_set(vp + "set", where, s);
              const std::string k = s.substr(0, s.find('='));
              if (ax.branch && !branch_may_differ(k))
                R.fail(vp + "set", where, "'" + k + "' decides the settled state",
                       "on an axis with branch = true only keys `ryudo run --from` may change: run.threads, run.parallel_min_discs, "
                       "motion.*, stages.shake.*, stages.load.*, outputs.*, piles, modifiers");
            }
          if (vt.get("case")) v.case_file = R.case_path(vp + "case", where, R.string(vt, vp, "case"));
          if (!vt.get("set") && !vt.get("case"))
            R.fail(vp + "set", where, "a variant with neither set nor case", "set = [...] (set = [] for the base case as it is) or case = \"...\"");
          ax.variants.push_back(std::move(v));
        }
      }
      std::set<std::string> seen;
      const char* lk = at.get("labels") ? "labels" : at.get("variants") ? "variants" : "values";
      for (const auto& v : ax.variants) {
        if (!safe_label(v.label))
          R.fail(pre + lk, at.get(lk), "label \"" + v.label + "\"", "labels of letters, digits, _ . + - (part of the run names)");
        if (!seen.insert(v.label).second)
          R.fail(pre + lk, at.get(lk), "label \"" + v.label + "\" appears twice", "distinct labels (or distinct values) along an axis");
      }
      sw.axes.push_back(std::move(ax));
    }
  }

  // base cases
  std::set<std::string> base_seen;
  const toml::node* cn = st.get("cases");
  for (size_t i = 0; i < cases.size(); ++i) {
    SweepBase b;
    b.case_file = R.case_path("sweep.cases", cn, cases[i]);
    if (!case_labels.empty()) {
      b.label = case_labels[i];
      if (!safe_label(b.label)) R.fail("sweep.case_labels", st.get("case_labels"), "label \"" + b.label + "\"", "letters, digits, _ . + - only");
    } else {
      try {
        b.label = sanitize(CaseFile::load(b.case_file).name());
      } catch (const InputError& e) {
        R.fail("sweep.cases", cn, fmt::format("base case {}: {}", i, e.what()), "a valid case file");
      }
    }
    if (!base_seen.insert(b.label).second)
      R.fail(case_labels.empty() ? "sweep.cases" : "sweep.case_labels", case_labels.empty() ? cn : st.get("case_labels"),
             "two base cases with the label \"" + b.label + "\"", "distinct labels: sweep.case_labels = [...]");
    sw.bases.push_back(std::move(b));
  }

  // expansion: bases × axes (file order) × seeds (innermost)
  std::vector<std::map<std::string, std::string>> flats;
  std::vector<size_t> pick(sw.axes.size(), 0);
  const std::vector<std::optional<long>> seeds =
      sw.seeds.empty() ? std::vector<std::optional<long>>{std::nullopt} : std::vector<std::optional<long>>(sw.seeds.begin(), sw.seeds.end());
  std::set<std::string> names;
  for (const auto& b : sw.bases) {
    std::fill(pick.begin(), pick.end(), 0);
    while (true) {
      for (const auto& seed : seeds) {
        SweepRow r;
        r.index = static_cast<int>(sw.rows.size());
        r.base = b.label;
        r.case_file = b.case_file;
        r.overrides = sw.set;
        std::vector<std::string> origin(sw.set.size(), "sweep.set");
        std::string group = b.label;
        for (size_t a = 0; a < sw.axes.size(); ++a) {
          const auto& v = sw.axes[a].variants[pick[a]];
          r.labels.emplace_back(sw.axes[a].name, v.label);
          group += "-" + v.label;
          if (!v.case_file.empty()) r.case_file = v.case_file;
          for (const auto& s : v.set) {
            r.overrides.push_back(s);
            origin.push_back("axes." + sw.axes[a].name);
          }
        }
        r.group = group;
        r.seed = seed;
        r.name = seed ? fmt::format("{}-s{}", group, *seed) : group;
        if (seed) {
          r.overrides.push_back(fmt::format("run.seed={}", *seed));
          origin.push_back("sweep.seeds");
        }
        if (!names.insert(r.name).second)
          R.fail("sweep", swn, "two rows named \"" + r.name + "\"", "distinct labels along every axis and base case");
        r.overrides.push_back("run.name=" + json_escape(r.name));
        origin.push_back("");
        try {
          const CaseFile cs = CaseFile::load(r.case_file, r.overrides);
          r.resolved = cs.resolved_toml();
          r.hash = case_hash(cs, r.resolved);
          r.settle_key = case_hash(cs, r.resolved, true);
          flats.push_back(flatten_case(cs));
        } catch (const InputError& e) {
          const std::string msg = e.what();
          std::string from;
          for (size_t k = 0; k < r.overrides.size(); ++k) {
            const std::string key = r.overrides[k].substr(0, r.overrides[k].find('='));
            if (!origin[k].empty() && msg.find(key) != std::string::npos) from = origin[k];
          }
          R.fail(from.empty() ? "sweep.cases" : from, nullptr, fmt::format("row {} ({}): {}", r.index, r.name, msg), "");
        }
        sw.rows.push_back(std::move(r));
      }
      size_t a = 0;
      for (; a < sw.axes.size(); ++a) {
        if (++pick[a] < sw.axes[a].variants.size()) break;
        pick[a] = 0;
      }
      if (a == sw.axes.size()) break;
    }
  }

  // branch axes: rows that differ only along such an axis must share the settled state
  for (size_t a = 0; a < sw.axes.size(); ++a) {
    if (!sw.axes[a].branch) continue;
    std::map<std::string, int> first;
    for (const auto& r : sw.rows) {
      std::string k = r.base + "|" + (r.seed ? std::to_string(*r.seed) : "");
      for (size_t j = 0; j < r.labels.size(); ++j)
        if (j != a) k += "|" + r.labels[j].second;
      auto [it, fresh] = first.emplace(k, r.index);
      if (fresh || sw.rows[it->second].settle_key == r.settle_key) continue;
      const auto& fa = flats[it->second];
      const auto& fb = flats[r.index];
      std::string key;
      for (const auto& [kk, vv] : fb)
        if (!branch_may_differ(kk) && (!fa.count(kk) || fa.at(kk) != vv)) { key = kk; break; }
      if (key.empty())
        for (const auto& [kk, vv] : fa)
          if (!branch_may_differ(kk) && !fb.count(kk)) { key = kk; break; }
      R.fail("axes." + sw.axes[a].name + ".branch", doc.at_path("axes." + sw.axes[a].name + ".branch").node(),
             fmt::format("rows {} and {} differ in '{}', which decides the settled state{}", it->second, r.index,
                         key.empty() ? std::string("a file the case names") : key,
                         key.empty() ? std::string() : " (" + (fa.count(key) ? fa.at(key) : std::string("absent")) + " vs " +
                                                           (fb.count(key) ? fb.at(key) : std::string("absent")) + ")"),
             "rows along an axis with branch = true that `ryudo run --from` can branch from one settled state "
             "(only motion, piles, modifiers, stages.shake/load, outputs may change)");
    }
  }
  // settled states: the first row of each settle key settles, the others branch from it
  if (sw.reuse_settled) {
    std::map<std::string, int> leader;
    for (auto& r : sw.rows) {
      auto [it, fresh] = leader.emplace(r.settle_key, r.index);
      if (!fresh) r.branch_of = it->second;
    }
  }
  return sw;
}

int Sweep::settle_runs() const {
  int n = 0;
  for (const auto& r : rows) n += r.branch_of < 0;
  return n;
}

std::string Sweep::manifest_toml() const {
  std::string s = "# ryudo sweep manifest (written by `ryudo sweep plan/run`; the sweep file is the input, this is a record)\n";
  s += "schema = 1\n";
  s += "sweep = " + json_escape(name) + "\n";
  s += "file = " + json_escape(fs::absolute(file).lexically_normal().string()) + "\n";
  s += fmt::format("rows = {}\nsettle_runs = {}\n", rows.size(), settle_runs());
  if (t_end > 0) s += fmt::format("t_end_s = {:.17g}\n", t_end);
  if (!build.empty()) s += "build = " + json_escape(build) + "   # the hash of the ryudo executable's bytes\n";
  for (const auto& r : rows) {
    s += fmt::format("\n[[row]]\nindex = {}\nname = {}\nbase = {}\ncase = {}\ngroup = {}\n", r.index, json_escape(r.name),
                     json_escape(r.base), json_escape(fs::absolute(r.case_file).lexically_normal().string()), json_escape(r.group));
    if (r.seed) s += fmt::format("seed = {}\n", *r.seed);
    s += "overrides = [";
    for (size_t k = 0; k < r.overrides.size(); ++k) s += (k ? ", " : "") + json_escape(r.overrides[k]);
    s += "]\n";
    for (const auto& [a, l] : r.labels) s += fmt::format("axis.{} = {}\n", a, json_escape(l));
    s += fmt::format("hash = \"{}\"\nsettle_key = \"{}\"\nbranch_of = {}\n", r.hash, r.settle_key, r.branch_of);
  }
  return s;
}

}  // namespace ryudo::io
