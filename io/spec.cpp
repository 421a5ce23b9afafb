#include "io/spec.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <functional>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace ryudo::io {

std::string SpecTable::where(const std::string& key) const {
  const toml::node* n = t_->get(key);
  return n ? fmt::format("{} (line {})", key_path(key), n->source().begin.line) : key_path(key);
}

bool SpecTable::has(const std::string& key) const { return t_->contains(key); }

std::vector<std::string> SpecTable::keys() const {
  std::vector<std::string> k;
  for (auto&& [name, v] : *t_) k.emplace_back(name.str());
  return k;
}

void SpecTable::allow(const std::set<std::string>& allowed, const std::string& expected) const {
  for (auto&& [k, v] : *t_)
    if (!allowed.count(std::string(k.str()))) {
      std::string list;
      for (auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(file(), fmt::format("{} (line {})", key_path(std::string(k.str())), v.source().begin.line), "unknown key",
                       expected.empty() ? "one of " + list : expected);
    }
}

std::optional<double> SpecTable::num(const std::string& key) const {
  const toml::node* n = t_->get(key);
  if (!n) return std::nullopt;
  if (auto v = n->value<double>()) return *v;
  throw InputError(file(), where(key), "not a number", "a number");
}

double SpecTable::num(const std::string& key, double fallback) const {
  const auto v = num(key);
  return v ? *v : fallback;
}

std::optional<std::string> SpecTable::str(const std::string& key) const {
  const toml::node* n = t_->get(key);
  if (!n) return std::nullopt;
  if (auto v = n->value<std::string>()) return *v;
  throw InputError(file(), where(key), "not a string", "a string");
}

std::vector<Vec2> SpecTable::points(const std::string& key) const {
  std::vector<Vec2> out;
  const toml::node* n = t_->get(key);
  if (!n) return out;
  const auto* arr = n->as_array();
  if (!arr) throw InputError(file(), key_path(key), "not an array", "[[x, y], ...] in m");
  for (size_t i = 0; i < arr->size(); ++i) {
    const auto* p = (*arr)[i].as_array();
    if (!p || p->size() != 2 || !(*p)[0].value<double>() || !(*p)[1].value<double>())
      throw InputError(file(), fmt::format("{}[{}]", key_path(key), i), "not a pair of numbers", "[x, y] in m");
    out.push_back({*(*p)[0].value<double>(), *(*p)[1].value<double>()});
  }
  return out;
}

std::vector<std::string> SpecTable::strs(const std::string& key) const {
  std::vector<std::string> out;
  const toml::node* n = t_->get(key);
  if (!n) return out;
  const auto* arr = n->as_array();
  if (!arr) throw InputError(file(), where(key), "not an array", "[\"...\", ...]");
  for (size_t i = 0; i < arr->size(); ++i) {
    auto v = (*arr)[i].value<std::string>();
    if (!v) throw InputError(file(), fmt::format("{}[{}]", key_path(key), i), "not a string", "a string");
    out.push_back(*v);
  }
  return out;
}

std::vector<double> SpecTable::nums(const std::string& key) const {
  std::vector<double> out;
  const toml::node* n = t_->get(key);
  if (!n) return out;
  const auto* arr = n->as_array();
  if (!arr) throw InputError(file(), where(key), "not an array", "[number, ...]");
  for (size_t i = 0; i < arr->size(); ++i) {
    auto v = (*arr)[i].value<double>();
    if (!v || !(*arr)[i].is_number()) throw InputError(file(), fmt::format("{}[{}]", key_path(key), i), "not a number", "a number");
    out.push_back(*v);
  }
  return out;
}

std::vector<long long> SpecTable::ints(const std::string& key) const {
  std::vector<long long> out;
  const toml::node* n = t_->get(key);
  if (!n) return out;
  const auto* arr = n->as_array();
  if (!arr) throw InputError(file(), where(key), "not an array", "[integer, ...]");
  for (size_t i = 0; i < arr->size(); ++i) {
    if (!(*arr)[i].is_integer())
      throw InputError(file(), fmt::format("{}[{}]", key_path(key), i), "not an integer", "an integer");
    out.push_back(*(*arr)[i].value<std::int64_t>());
  }
  return out;
}

std::optional<long long> SpecTable::integer(const std::string& key) const {
  const toml::node* n = t_->get(key);
  if (!n) return std::nullopt;
  if (!n->is_integer()) throw InputError(file(), where(key), "not an integer", "an integer");
  return *n->value<std::int64_t>();
}

std::optional<bool> SpecTable::flag(const std::string& key) const {
  const toml::node* n = t_->get(key);
  if (!n) return std::nullopt;
  if (!n->is_boolean()) throw InputError(file(), where(key), "not true or false", "true or false");
  return *n->value<bool>();
}

int SpecTable::line(const std::string& key) const {
  const toml::node* n = t_->get(key);
  return n ? static_cast<int>(n->source().begin.line) : 0;
}

std::vector<SpecTable> SpecTable::tables(const std::string& key) const {
  std::vector<SpecTable> out;
  const toml::node* n = t_->get(key);
  if (!n) return out;
  const auto* arr = n->as_array();
  if (!arr) throw InputError(file(), where(key), "not an array of tables", "[[" + key + "]] tables");
  for (size_t i = 0; i < arr->size(); ++i) {
    const auto* t = (*arr)[i].as_table();
    const std::string p = fmt::format("{}[{}]", key_path(key), i);
    if (!t) throw InputError(file(), p, "not a table", "[[" + key + "]]");
    SpecTable s = *this;
    s.t_ = t;
    s.path_ = p;
    out.push_back(std::move(s));
  }
  return out;
}

std::optional<SpecTable> SpecTable::table(const std::string& key) const {
  const toml::node* n = t_->get(key);
  if (!n) return std::nullopt;
  const auto* t = n->as_table();
  if (!t) throw InputError(file(), where(key), "not a table", "[" + key_path(key) + "]");
  SpecTable s = *this;
  s.t_ = t;
  s.path_ = key_path(key);
  return s;
}

SpecTable parse_spec(const std::string& text, const std::string& file, const std::string& what) {
  auto root = std::make_shared<toml::table>();
  try {
    *root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, fmt::format("line {}", e.source().begin.line), std::string(e.description()), what);
  }
  SpecTable s;
  s.root_ = root;
  s.t_ = root.get();
  s.file_ = std::make_shared<const std::string>(file);
  return s;
}

SpecTable read_spec(const std::filesystem::path& path, const std::string& what) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const std::exception&) {
    throw InputError(path.string(), "", "cannot be read", what);
  }
  return parse_spec(text, path.string(), what);
}

std::map<std::string, std::string> flatten_toml(const std::string& text, const std::string& file) {
  std::map<std::string, std::string> out;
  const toml::table t = toml::parse(text, file);
  std::function<void(const toml::table&, const std::string&)> walk = [&](const toml::table& tb, const std::string& pre) {
    for (const auto& [k, v] : tb) {
      const std::string key = pre.empty() ? std::string(k.str()) : pre + "." + std::string(k.str());
      if (const auto* sub = v.as_table()) walk(*sub, key);
      else {
        std::ostringstream s;
        v.visit([&](const auto& n) { s << n; });
        out[key] = s.str();
      }
    }
  };
  walk(t, "");
  return out;
}

std::map<std::string, std::string> read_flat_toml(const std::filesystem::path& p, const std::string& what) {
  std::map<std::string, std::string> out;
  toml::table t;
  try {
    t = toml::parse_file(p.string());
  } catch (const toml::parse_error& e) {
    throw InputError(p.string(), fmt::format("line {}", e.source().begin.line), std::string(e.description()), what);
  }
  std::function<void(const toml::table&, const std::string&)> walk = [&](const toml::table& tb, const std::string& pre) {
    for (const auto& [k, v] : tb) {
      const std::string key = pre.empty() ? std::string(k.str()) : pre + "." + std::string(k.str());
      if (const auto* sub = v.as_table()) walk(*sub, key);
      else if (const auto* s = v.as_string()) out[key] = s->get();
      else {
        std::ostringstream ss;
        v.visit([&](const auto& n) { ss << n; });
        out[key] = ss.str();
      }
    }
  };
  walk(t, "");
  return out;
}

}  // namespace ryudo::io
