#include "io/geo_script.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <set>

#include "core/error.hpp"

namespace ryudo::io {

namespace {

const char* kSubset =
    "a statement of the geometry subset ryudo reads: name = expression; Point(n) = {x, y, 0[, size]}; "
    "Line(n) = {p1, p2}; Curve Loop(n) = {lines}; Plane Surface(n) = {loops}; "
    "Physical Surface(\"name\") = {surfaces}; Physical Curve(\"name\") = {lines} (docs/case-format.md)";

struct Tok {
  enum Kind { Ident, Number, String, Punct, End } kind;
  std::string text;
  double num = 0;
  int line = 0;
};

class Lexer {
 public:
  Lexer(const std::string& s, const std::string& file) : s_(s), file_(file) {}

  std::vector<Tok> run() {
    std::vector<Tok> out;
    while (true) {
      skip();
      if (i_ >= s_.size()) break;
      const char c = s_[i_];
      if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        size_t j = i_;
        while (j < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[j])) || s_[j] == '_')) ++j;
        if (j - i_ > 64) fail(line_, "a name of " + std::to_string(j - i_) + " characters", "a name of at most 64");
        out.push_back({Tok::Ident, s_.substr(i_, j - i_), 0, line_});
        i_ = j;
      } else if (std::isdigit(static_cast<unsigned char>(c)) ||
                 (c == '.' && i_ + 1 < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_ + 1])))) {
        size_t j = i_;
        while (j < s_.size() && std::isdigit(static_cast<unsigned char>(s_[j]))) ++j;
        if (j < s_.size() && s_[j] == '.') {
          ++j;
          while (j < s_.size() && std::isdigit(static_cast<unsigned char>(s_[j]))) ++j;
        }
        if (j < s_.size() && (s_[j] == 'e' || s_[j] == 'E')) {
          size_t k = j + 1;
          if (k < s_.size() && (s_[k] == '+' || s_[k] == '-')) ++k;
          if (k < s_.size() && std::isdigit(static_cast<unsigned char>(s_[k]))) {
            while (k < s_.size() && std::isdigit(static_cast<unsigned char>(s_[k]))) ++k;
            j = k;
          }
        }
        const std::string t = s_.substr(i_, j - i_);
        if (t.size() > 64) fail(line_, "a number of " + std::to_string(t.size()) + " characters", "a number");
        Tok k{Tok::Number, t, std::strtod(t.c_str(), nullptr), line_};
        if (!std::isfinite(k.num)) fail(line_, "the number " + t + " (not finite)", "a finite number");
        out.push_back(k);
        i_ = j;
      } else if (c == '"') {
        size_t j = i_ + 1;
        while (j < s_.size() && s_[j] != '"') {
          const unsigned char u = static_cast<unsigned char>(s_[j]);
          if (u == '\n' || u == '\\' || u < 0x20 || u > 0x7e)
            fail(line_, u == '\n' ? "a string not closed on its line" : "a character in a string that is not plain printable ASCII",
                 "a physical name of letters, digits and punctuation, in double quotes");
          ++j;
        }
        if (j >= s_.size()) fail(line_, "a string not closed", "a closing \"");
        if (j - i_ - 1 > 256) fail(line_, "a string of " + std::to_string(j - i_ - 1) + " characters", "at most 256");
        out.push_back({Tok::String, s_.substr(i_ + 1, j - i_ - 1), 0, line_});
        i_ = j + 1;
      } else if (std::string("(){}[],;=+-*/^%.:").find(c) != std::string::npos) {
        out.push_back({Tok::Punct, std::string(1, c), 0, line_});
        ++i_;
      } else if (static_cast<unsigned char>(c) > 0x20 && static_cast<unsigned char>(c) < 0x7f) {
        // any other printable character ('>', '#', '$', ...) is a token the parser refuses where it stands
        out.push_back({Tok::Punct, std::string(1, c), 0, line_});
        ++i_;
      } else {
        fail(line_, fmt::format("the byte 0x{:02x}", static_cast<unsigned char>(c)),
             "plain ASCII outside comments; " + std::string(kSubset));
      }
    }
    out.push_back({Tok::End, "end of file", 0, line_});
    return out;
  }

 private:
  const std::string& s_;
  const std::string& file_;
  size_t i_ = 0;
  int line_ = 1;

  [[noreturn]] void fail(int line, const std::string& found, const std::string& expected) {
    throw InputError(file_, "line " + std::to_string(line), found, expected);
  }

  void skip() {
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (c == '\n') {
        ++line_;
        ++i_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        ++i_;
      } else if (c == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '/') {
        while (i_ < s_.size() && s_[i_] != '\n') ++i_;
      } else if (c == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '*') {
        const int start = line_;
        i_ += 2;
        while (i_ + 1 < s_.size() && !(s_[i_] == '*' && s_[i_ + 1] == '/')) {
          if (s_[i_] == '\n') ++line_;
          ++i_;
        }
        if (i_ + 1 >= s_.size()) fail(start, "a /* comment that is never closed", "*/");
        i_ += 2;
      } else {
        return;
      }
    }
  }
};

// Words that name a gmsh construct outside the subset and so may not be variable names either.
bool reserved(const std::string& w) {
  static const std::set<std::string> k = {"Point", "Line", "Curve", "Loop", "Plane", "Surface", "Physical", "Pi"};
  return k.count(w) > 0;
}

class Parser {
 public:
  Parser(std::vector<Tok> t, const std::string& file) : t_(std::move(t)), file_(file) {}

  GeoScript run() {
    while (peek().kind != Tok::End) statement();
    return std::move(g_);
  }

 private:
  std::vector<Tok> t_;
  const std::string& file_;
  size_t i_ = 0;
  int depth_ = 0;
  GeoScript g_;
  std::map<std::string, double> vars_;
  std::map<int, size_t> points_, lines_, loops_, surfaces_;
  std::map<std::pair<int, int>, int> phys_tags_;           // (dim, tag) -> line
  std::map<std::pair<int, std::string>, int> phys_names_;  // (dim, name) -> line
  int max_phys_ = 0;

  const Tok& peek(size_t k = 0) const { return t_[std::min(i_ + k, t_.size() - 1)]; }
  const Tok& next() {
    const Tok& t = t_[i_];
    if (i_ + 1 < t_.size()) ++i_;
    return t;
  }
  [[noreturn]] void fail(int line, const std::string& found, const std::string& expected) const {
    throw InputError(file_, "line " + std::to_string(line), found, expected);
  }
  static std::string show(const Tok& t) {
    switch (t.kind) {
      case Tok::Ident: return "'" + t.text + "'";
      case Tok::Number: return "the number " + t.text;
      case Tok::String: return "the string \"" + t.text + "\"";
      case Tok::Punct: return "'" + t.text + "'";
      case Tok::End: return "the end of the file";
    }
    return "?";
  }
  void expect(const char* p) {
    const Tok& t = peek();
    if (t.kind != Tok::Punct || t.text != p) fail(t.line, "found " + show(t), std::string("'") + p + "'");
    next();
  }
  bool accept(const char* p) {
    if (peek().kind == Tok::Punct && peek().text == p) {
      next();
      return true;
    }
    return false;
  }
  [[noreturn]] void refuse(const Tok& t, const std::string& construct) const {
    fail(t.line, "'" + construct + "' is not in the geometry subset ryudo reads (nothing outside the geometry is allowed)",
         kSubset);
  }

  // ---- expressions
  double expr() {
    if (++depth_ > 200) fail(peek().line, "an expression nested more than 200 deep", "a simple expression");
    double v = term();
    while (peek().kind == Tok::Punct && (peek().text == "+" || peek().text == "-")) {
      const bool plus = next().text == "+";
      const double r = term();
      v = plus ? v + r : v - r;
    }
    --depth_;
    return v;
  }
  double term() {
    double v = unary();
    while (peek().kind == Tok::Punct && (peek().text == "*" || peek().text == "/" || peek().text == "%")) {
      const std::string op = next().text;
      const double r = unary();
      v = op == "*" ? v * r : op == "/" ? v / r : std::fmod(v, r);
    }
    return v;
  }
  double unary() {
    if (++depth_ > 200) fail(peek().line, "an expression nested more than 200 deep", "a simple expression");
    double v;
    if (accept("-")) v = -unary();
    else if (accept("+")) v = unary();
    else v = power();
    --depth_;
    return v;
  }
  double power() {
    const double b = primary();
    if (accept("^")) return std::pow(b, unary());
    return b;
  }
  double primary() {
    const Tok& t = next();
    if (t.kind == Tok::Number) return t.num;
    if (t.kind == Tok::Punct && t.text == "(") {
      const double v = expr();
      expect(")");
      return v;
    }
    if (t.kind == Tok::Ident) {
      if (peek().kind == Tok::Punct && peek().text == "(") return call(t);
      if (t.text == "Pi") return M_PI;
      auto it = vars_.find(t.text);
      if (it == vars_.end()) {
        if (peek().kind == Tok::Punct && (peek().text == "." || peek().text == "["))
          refuse(t, t.text + peek().text + "...");
        fail(t.line, "the variable '" + t.text + "' is not defined above", "a number or a variable assigned earlier");
      }
      return it->second;
    }
    fail(t.line, "found " + show(t), "a number, a variable or '('");
  }
  double call(const Tok& f) {
    static const std::map<std::string, int> arity = {
        {"Sqrt", 1}, {"Sin", 1},  {"Cos", 1},   {"Tan", 1},  {"Asin", 1},  {"Acos", 1},  {"Atan", 1},
        {"Atan2", 2}, {"Exp", 1}, {"Log", 1},   {"Log10", 1}, {"Fabs", 1}, {"Abs", 1},   {"Floor", 1},
        {"Ceil", 1},  {"Round", 1}, {"Fmod", 2}, {"Hypot", 2}, {"Min", 2},  {"Max", 2}};
    auto it = arity.find(f.text);
    if (it == arity.end()) refuse(f, f.text + "(...)");
    expect("(");
    double a[2] = {0, 0};
    for (int k = 0; k < it->second; ++k) {
      if (k) expect(",");
      a[k] = expr();
    }
    expect(")");
    const std::string& n = f.text;
    if (n == "Sqrt") return std::sqrt(a[0]);
    if (n == "Sin") return std::sin(a[0]);
    if (n == "Cos") return std::cos(a[0]);
    if (n == "Tan") return std::tan(a[0]);
    if (n == "Asin") return std::asin(a[0]);
    if (n == "Acos") return std::acos(a[0]);
    if (n == "Atan") return std::atan(a[0]);
    if (n == "Atan2") return std::atan2(a[0], a[1]);
    if (n == "Exp") return std::exp(a[0]);
    if (n == "Log") return std::log(a[0]);
    if (n == "Log10") return std::log10(a[0]);
    if (n == "Fabs" || n == "Abs") return std::fabs(a[0]);
    if (n == "Floor") return std::floor(a[0]);
    if (n == "Ceil") return std::ceil(a[0]);
    if (n == "Round") return std::round(a[0]);
    if (n == "Fmod") return std::fmod(a[0], a[1]);
    if (n == "Hypot") return std::hypot(a[0], a[1]);
    if (n == "Min") return std::fmin(a[0], a[1]);
    return std::fmax(a[0], a[1]);
  }
  double value(const char* what) {
    const int line = peek().line;
    const double v = expr();
    if (!std::isfinite(v)) fail(line, std::string("the ") + what + " is not finite", std::string("a finite ") + what);
    return v;
  }
  int tag(const char* what, bool allow_negative = false) {
    const int line = peek().line;
    const double v = value(what);
    if (v != std::floor(v) || std::fabs(v) > 2147483647.0 || v == 0 || (!allow_negative && v < 0))
      fail(line, fmt::format("{} {:g}", what, v),
           allow_negative ? "a nonzero integer tag (negative: the curve reversed)" : "a positive integer tag");
    return static_cast<int>(v);
  }
  std::vector<int> tag_list(const char* what, bool allow_negative = false) {
    const int line = peek().line;
    expect("{");
    std::vector<int> v;
    if (!(peek().kind == Tok::Punct && peek().text == "}")) {
      do v.push_back(tag(what, allow_negative));
      while (accept(","));
    }
    expect("}");
    if (v.empty()) fail(line, "an empty list", std::string("at least one ") + what);
    return v;
  }

  // ---- statements
  void end_statement() { expect(";"); }

  int paren_tag(const char* what) {
    expect("(");
    const int t = tag(what);
    expect(")");
    expect("=");
    return t;
  }

  void statement() {
    const Tok t = next();
    if (t.kind != Tok::Ident) fail(t.line, "found " + show(t), kSubset);
    const std::string& w = t.text;
    if (w == "Point") return point(t);
    if (w == "Line" && peek().kind == Tok::Ident && peek().text == "Loop") {
      next();
      return loop(t);
    }
    if (w == "Line") return line(t);
    if (w == "Curve" || w == "Plane" || w == "Physical") {
      const Tok& u = peek();
      const std::string second = u.kind == Tok::Ident ? u.text : "";
      if (w == "Curve" && second == "Loop") { next(); return loop(t); }
      if (w == "Plane" && second == "Surface") { next(); return surface(t); }
      if (w == "Physical" && (second == "Surface" || second == "Curve" || second == "Line")) {
        next();
        return physical(t, second == "Surface" ? 2 : 1);
      }
      refuse(t, second.empty() ? w : w + " " + second);
    }
    if (peek().kind == Tok::Punct && peek().text == "=" && !reserved(w)) {
      next();
      const double v = value("value");
      end_statement();
      vars_[w] = v;
      return;
    }
    if (peek().kind == Tok::Punct && (peek().text == "." || peek().text == "(" || peek().text == "["))
      refuse(t, w + peek().text + "...");
    refuse(t, w);
  }

  void point(const Tok& kw) {
    const int tg = paren_tag("point tag");
    const int line = kw.line;
    expect("{");
    std::vector<double> c;
    do c.push_back(value("coordinate"));
    while (accept(","));
    expect("}");
    end_statement();
    if (c.size() != 3 && c.size() != 4)
      fail(line, fmt::format("Point({}) with {} values", tg, c.size()), "{x, y, z} or {x, y, z, mesh size}");
    if (c[2] != 0) fail(line, fmt::format("Point({}) has z = {:g}", tg, c[2]), "z = 0 (a 2-D geometry in the x-y plane)");
    if (std::fabs(c[0]) > 1e7 || std::fabs(c[1]) > 1e7)
      fail(line, fmt::format("Point({}) at ({:g}, {:g})", tg, c[0], c[1]), "coordinates within ±1e7 m");
    if (auto it = points_.find(tg); it != points_.end())
      fail(line, fmt::format("Point({}) defined again (first on line {})", tg, g_.points[it->second].line),
           "each point tag defined once");
    points_[tg] = g_.points.size();
    g_.points.push_back({tg, c[0], c[1], c[2], c.size() == 4 ? c[3] : 0.0, line});
  }

  void line(const Tok& kw) {
    const int tg = paren_tag("line tag");
    const int line = kw.line;
    auto ends = tag_list("point tag");
    end_statement();
    if (ends.size() != 2) fail(line, fmt::format("Line({}) with {} points", tg, ends.size()), "{start point, end point}");
    for (int p : ends)
      if (!points_.count(p)) fail(line, fmt::format("Line({}) uses Point({}), which is not defined above", tg, p), "a defined point");
    if (ends[0] == ends[1]) fail(line, fmt::format("Line({}) starts and ends at Point({})", tg, ends[0]), "two different points");
    if (auto it = lines_.find(tg); it != lines_.end())
      fail(line, fmt::format("Line({}) defined again (first on line {})", tg, g_.lines[it->second].line),
           "each line tag defined once");
    lines_[tg] = g_.lines.size();
    g_.lines.push_back({tg, ends[0], ends[1], line});
  }

  void loop(const Tok& kw) {
    const int tg = paren_tag("curve loop tag");
    const int line = kw.line;
    auto cs = tag_list("line tag", true);
    end_statement();
    std::set<int> seen;
    for (int c : cs) {
      if (!lines_.count(std::abs(c)))
        fail(line, fmt::format("Curve Loop({}) uses Line({}), which is not defined above", tg, std::abs(c)), "a defined line");
      if (!seen.insert(std::abs(c)).second)
        fail(line, fmt::format("Curve Loop({}) uses Line({}) twice", tg, std::abs(c)), "each line once in a loop");
    }
    auto from = [&](int c) { const auto& l = g_.lines[lines_.at(std::abs(c))]; return c > 0 ? l.start : l.end; };
    auto to = [&](int c) { const auto& l = g_.lines[lines_.at(std::abs(c))]; return c > 0 ? l.end : l.start; };
    for (size_t k = 0; k < cs.size(); ++k) {
      const int a = cs[k], b = cs[(k + 1) % cs.size()];
      if (to(a) != from(b))
        fail(line, fmt::format("Curve Loop({}) is not closed in the order given: line {} ends at Point({}), line {} starts at Point({})",
                               tg, a, to(a), b, from(b)),
             "signed lines, each starting where the one before ends, the last ending where the first starts");
    }
    if (auto it = loops_.find(tg); it != loops_.end())
      fail(line, fmt::format("Curve Loop({}) defined again (first on line {})", tg, g_.loops[it->second].line),
           "each curve loop tag defined once");
    loops_[tg] = g_.loops.size();
    g_.loops.push_back({tg, cs, line});
  }

  void surface(const Tok& kw) {
    const int tg = paren_tag("surface tag");
    const int line = kw.line;
    auto ls = tag_list("curve loop tag");
    end_statement();
    for (int l : ls)
      if (!loops_.count(l))
        fail(line, fmt::format("Plane Surface({}) uses Curve Loop({}), which is not defined above", tg, l), "a defined curve loop");
    if (auto it = surfaces_.find(tg); it != surfaces_.end())
      fail(line, fmt::format("Plane Surface({}) defined again (first on line {})", tg, g_.surfaces[it->second].line),
           "each surface tag defined once");
    surfaces_[tg] = g_.surfaces.size();
    g_.surfaces.push_back({tg, ls, line});
  }

  void physical(const Tok& kw, int dim) {
    const int line = kw.line;
    const char* kind = dim == 2 ? "Physical Surface" : "Physical Curve";
    expect("(");
    std::string name;
    int tg = 0;
    if (peek().kind == Tok::String) {
      name = next().text;
      if (name.empty()) fail(line, std::string(kind) + " with an empty name", "a name");
      if (accept(",")) tg = tag("physical tag");
    } else {
      tg = tag("physical tag");
    }
    expect(")");
    expect("=");
    auto ents = tag_list(dim == 2 ? "surface tag" : "line tag");
    end_statement();
    for (int e : ents)
      if (!(dim == 2 ? surfaces_ : lines_).count(e))
        fail(line, fmt::format("{} uses {}({}), which is not defined above", kind, dim == 2 ? "Plane Surface" : "Line", e),
             dim == 2 ? "a defined plane surface" : "a defined line");
    if (tg == 0) tg = max_phys_ + 1;
    if (auto it = phys_tags_.find({dim, tg}); it != phys_tags_.end())
      fail(line, fmt::format("{} with tag {} defined again (first on line {})", kind, tg, it->second), "each physical group once");
    if (!name.empty()) {
      if (auto it = phys_names_.find({dim, name}); it != phys_names_.end())
        fail(line, fmt::format("{}(\"{}\") defined again (first on line {})", kind, name, it->second),
             "each physical group once (list all its entities in one statement)");
      phys_names_[{dim, name}] = line;
    }
    phys_tags_[{dim, tg}] = line;
    max_phys_ = std::max(max_phys_, tg);
    g_.physicals.push_back({dim, tg, name, ents, line});
  }
};

}  // namespace

GeoScript parse_geo(const std::string& text, const std::string& file) {
  if (text.size() > kMaxGeoBytes)
    throw InputError(file, "", fmt::format("{} bytes", text.size()), fmt::format("a .geo file of at most {} bytes", kMaxGeoBytes));
  return Parser(Lexer(text, file).run(), file).run();
}

}  // namespace ryudo::io
