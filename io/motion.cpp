#include "io/motion.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <limits>
#include <regex>
#include <sstream>

#include <gsl/gsl_fft_complex.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/paths.hpp"

namespace ryudo::io {

namespace {

struct Line {
  int number;  // 1-based
  std::string text;
};

std::vector<Line> split_lines(const std::string& text) {
  std::vector<Line> out;
  std::string cur;
  int n = 1;
  for (char c : text) {
    if (c == '\n') {
      if (!cur.empty() && cur.back() == '\r') cur.pop_back();
      out.push_back({n++, cur});
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) {
    if (cur.back() == '\r') cur.pop_back();
    out.push_back({n, cur});
  }
  return out;
}

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

std::string upper(std::string s) {
  for (auto& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string lower(std::string s) {
  for (auto& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_blank(const std::string& s) { return trim(s).empty(); }

// Splits on whitespace and commas.
std::vector<std::string> tokens(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (std::isspace(static_cast<unsigned char>(c)) || c == ',') {
      if (!cur.empty()) out.push_back(cur), cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

bool parse_double(const std::string& tok, double& v) {
  if (tok.empty()) return false;
  const char* b = tok.c_str();
  char* e = nullptr;
  v = std::strtod(b, &e);
  return e == b + tok.size();
}

bool looks_numeric(const std::string& tok) {
  double v;
  return parse_double(tok, v);
}

// A number from a data line; NaN/inf and unparsable tokens are errors naming the line.
double value_at(const std::string& file, const Line& ln, const std::string& tok, const std::string& what) {
  double v;
  if (!parse_double(tok, v))
    throw InputError(file, fmt::format("line {}", ln.number), fmt::format("'{}' is not a number", tok),
                     what);
  if (!std::isfinite(v))
    throw InputError(file, fmt::format("line {}", ln.number), fmt::format("'{}' (not finite)", tok),
                     "a finite " + what);
  return v;
}

void check_dt(const std::string& file, const std::string& where, double dt) {
  if (!std::isfinite(dt) || dt <= 0)
    throw InputError(file, where, fmt::format("time step dt = {}", dt), "a positive, finite dt in seconds");
  if (dt > 1.0)
    throw InputError(file, where, fmt::format("time step dt = {} s", dt),
                     "an accelerogram step below 1 s (is dt given in ms or is the field wrong?)");
  if (dt < kMinMotionDt)
    throw InputError(file, where, fmt::format("time step dt = {:g} s", dt),
                     fmt::format("an accelerogram step of at least {:g} s (no accelerograph samples faster)", kMinMotionDt));
}

// A header's point count: positive and no more than a record can hold (checked before any memory is reserved).
void check_npts(const std::string& file, const std::string& where, long npts) {
  if (npts <= 0) throw InputError(file, where, fmt::format("NPTS = {}", npts), "a positive number of points");
  if (static_cast<unsigned long>(npts) > kMaxMotionSamples)
    throw InputError(file, where, fmt::format("NPTS = {}, more samples than a record may hold", npts),
                     fmt::format("at most {} samples", kMaxMotionSamples));
}

void check_count(const std::string& file, const std::vector<Line>& lines, size_t header_npts, size_t found) {
  if (header_npts == found) return;
  const int last = lines.empty() ? 0 : lines.back().number;
  if (found < header_npts)
    throw InputError(file, fmt::format("line {} (end of file)", last),
                     fmt::format("truncated record: {} values, but the header says NPTS = {}", found, header_npts),
                     fmt::format("{} values", header_npts));
  throw InputError(file, fmt::format("line {} (end of file)", last),
                   fmt::format("{} values, but the header says NPTS = {}", found, header_npts),
                   "the point count of the header");
}

// The units named by a header line (or "" if none).
std::string units_from_header(const std::string& line) {
  const std::string u = upper(line);
  if (u.find("UNITS OF G") != std::string::npos || u.find("(G)") != std::string::npos ||
      std::regex_search(u, std::regex(R"(\bIN\s+G\b)")))
    return "g";
  if (u.find("CM/S") != std::string::npos || u.find("GAL") != std::string::npos ||
      u.find("CM/SEC") != std::string::npos)
    return "gal";
  if (u.find("M/S") != std::string::npos || u.find("M/SEC") != std::string::npos) return "m/s2";
  return "";
}

struct Parsed {
  std::string format, units, component;
  double dt = 0;
  std::vector<double> values;  // file units
};

Parsed parse_at2(const std::string& file, const std::vector<Line>& lines) {
  if (lines.size() < 4)
    throw InputError(file, fmt::format("line {}", lines.size()),
                     fmt::format("only {} line(s)", lines.size()),
                     "a PEER AT2 record: 4 header lines (title, event/station/component, units, NPTS and DT), "
                     "then the values");
  Parsed p;
  p.format = "at2";
  p.component = trim(lines[1].text);
  for (int i = 0; i < 3; ++i)
    if (p.units.empty()) p.units = units_from_header(lines[size_t(i)].text);
  const std::string h4 = upper(lines[3].text);
  long npts = -1;
  std::smatch m;
  if (std::regex_search(h4, m, std::regex(R"(NPTS\s*=\s*([-+0-9]+))"))) {
    npts = std::strtol(m[1].str().c_str(), nullptr, 10);
    std::smatch md;
    if (!std::regex_search(h4, md, std::regex(R"(DT\s*=\s*([-+0-9.eE]+))")))
      throw InputError(file, "line 4", fmt::format("'{}' has no DT", trim(lines[3].text)),
                       "'NPTS= <n>, DT= <step> SEC'");
    double dt;
    if (!parse_double(md[1].str(), dt))
      throw InputError(file, "line 4", fmt::format("DT '{}' is not a number", md[1].str()), "a time step in s");
    p.dt = dt;
  } else {
    // old layout: "4096    0.0100    NPTS, DT"
    const auto t = tokens(lines[3].text);
    double a, b;
    if (t.size() < 2 || !parse_double(t[0], a) || !parse_double(t[1], b) ||
        h4.find("NPTS") == std::string::npos || h4.find("DT") == std::string::npos)
      throw InputError(file, "line 4", fmt::format("'{}'", trim(lines[3].text)),
                       "the point count and time step: 'NPTS= <n>, DT= <s> SEC' or '<n> <dt> NPTS, DT'");
    if (a != std::floor(a)) throw InputError(file, "line 4", fmt::format("NPTS = {}", t[0]), "an integer");
    npts = std::fabs(a) < 9e18 ? long(a) : (a < 0 ? -1 : std::numeric_limits<long>::max());
    p.dt = b;
  }
  check_npts(file, "line 4", npts);
  check_dt(file, "line 4 (DT)", p.dt);

  // A Fortran format in the header (e.g. 8F10.5) means fixed-width fields.
  int width = 0;
  for (int i = 0; i < 4; ++i) {
    std::smatch f;
    const std::string u = upper(lines[size_t(i)].text);
    if (std::regex_search(u, f, std::regex(R"(\b(\d+)\s*[FE](\d+)\.(\d+)\b)"))) {
      width = std::atoi(f[2].str().c_str());
      break;
    }
  }
  // no more than the text can hold: a header's NPTS alone never sizes an allocation
  size_t text_bytes = 0;
  for (size_t li = 4; li < lines.size(); ++li) text_bytes += lines[li].text.size() + 1;
  p.values.reserve(std::min(size_t(npts), text_bytes / 2 + 1));
  for (size_t li = 4; li < lines.size(); ++li) {
    const Line& ln = lines[li];
    if (is_blank(ln.text)) continue;
    if (width > 0) {
      std::string s = ln.text;
      while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
      for (size_t pos = 0; pos < s.size(); pos += size_t(width)) {
        const std::string field = trim(s.substr(pos, size_t(width)));
        if (field.empty()) continue;
        p.values.push_back(value_at(file, ln, field, "acceleration value"));
      }
    } else {
      for (const auto& tok : tokens(ln.text)) p.values.push_back(value_at(file, ln, tok, "acceleration value"));
    }
  }
  check_count(file, lines, size_t(npts), p.values.size());
  return p;
}

// "NPTS dt" on a line: true if the line is exactly an integer and a number.
bool npts_dt_line(const std::string& text, long& npts, double& dt) {
  const auto t = tokens(text);
  double a;
  if (t.size() != 2 || !parse_double(t[0], a) || !parse_double(t[1], dt)) return false;
  if (a != std::floor(a) || t[0].find_first_of(".eE") != std::string::npos) return false;
  npts = std::fabs(a) < 9e18 ? long(a) : (a < 0 ? -1 : std::numeric_limits<long>::max());
  return true;
}

Parsed parse_eqsig(const std::string& file, const std::vector<Line>& lines) {
  Parsed p;
  p.format = "eqsig";
  if (lines.size() < 2)
    throw InputError(file, fmt::format("line {}", lines.size()), "no 'NPTS dt' line",
                     "line 1 a name, line 2 'NPTS dt', then one value a line");
  p.component = trim(lines[0].text);
  long npts;
  if (!npts_dt_line(lines[1].text, npts, p.dt))
    throw InputError(file, "line 2", fmt::format("'{}'", trim(lines[1].text)), "'NPTS dt' (an integer and a step in s)");
  check_npts(file, "line 2", npts);
  check_dt(file, "line 2 (dt)", p.dt);
  for (size_t li = 2; li < lines.size(); ++li) {
    if (is_blank(lines[li].text)) continue;
    for (const auto& tok : tokens(lines[li].text))
      p.values.push_back(value_at(file, lines[li], tok, "acceleration value"));
  }
  check_count(file, lines, size_t(npts), p.values.size());
  return p;
}

// Checks that every time step equals the first (within 1e-3 of it) and returns dt from the end points.
double uniform_dt(const std::string& file, const std::vector<double>& t, const std::vector<int>& line_of) {
  if (t.size() < 2) return 0;
  const double step0 = t[1] - t[0];
  if (!(step0 > 0))
    throw InputError(file, fmt::format("line {}", line_of[1]),
                     fmt::format("t = {:.6g} s follows t = {:.6g} s", t[1], t[0]), "increasing times");
  for (size_t i = 2; i < t.size(); ++i) {
    const double step = t[i] - t[i - 1];
    if (std::fabs(step - step0) > 1e-3 * step0)
      throw InputError(file, fmt::format("line {}", line_of[i]),
                       fmt::format("non-uniform time step: t = {:.6g} s follows t = {:.6g} s (step {:.6g} s; the "
                                   "first step is {:.6g} s)",
                                   t[i], t[i - 1], step, step0),
                       "a uniform time step");
  }
  return (t.back() - t.front()) / double(t.size() - 1);
}

Parsed parse_deepsoil(const std::string& file, const std::vector<Line>& lines) {
  Parsed p;
  p.format = "deepsoil";
  p.component = file.empty() ? std::string("deepsoil record") : std::filesystem::path(file).filename().string();
  long npts;
  if (lines.empty() || !npts_dt_line(lines[0].text, npts, p.dt))
    throw InputError(file, "line 1", lines.empty() ? std::string("empty") : fmt::format("'{}'", trim(lines[0].text)),
                     "'NPTS dt' (an integer and a step in s)");
  check_npts(file, "line 1", npts);
  check_dt(file, "line 1 (dt)", p.dt);
  std::vector<double> t;
  std::vector<int> line_of;
  for (size_t li = 1; li < lines.size(); ++li) {
    if (is_blank(lines[li].text)) continue;
    const auto tk = tokens(lines[li].text);
    if (tk.size() != 2)
      throw InputError(file, fmt::format("line {}", lines[li].number), fmt::format("{} field(s)", tk.size()),
                       "two fields: time (s) and acceleration");
    t.push_back(value_at(file, lines[li], tk[0], "time"));
    p.values.push_back(value_at(file, lines[li], tk[1], "acceleration value"));
    line_of.push_back(lines[li].number);
  }
  check_count(file, lines, size_t(npts), p.values.size());
  const double dt_t = uniform_dt(file, t, line_of);
  if (t.size() >= 2 && std::fabs(dt_t - p.dt) > 1e-3 * p.dt)
    throw InputError(file, "line 1 (dt)",
                     fmt::format("the header says dt = {:.6g} s, the time column steps by {:.6g} s", p.dt, dt_t),
                     "the same step in both");
  return p;
}

Parsed parse_csv(const std::string& file, const std::vector<Line>& lines) {
  Parsed p;
  p.format = "csv";
  p.component = file.empty() ? std::string("csv record") : std::filesystem::path(file).filename().string();
  double dt_key = 0;
  bool have_dt_key = false;
  std::vector<std::string> header;
  int header_line = 0;
  std::vector<std::vector<double>> rows;
  std::vector<int> line_of;
  for (const auto& ln : lines) {
    const std::string s = trim(ln.text);
    if (s.empty()) continue;
    if (s[0] == '#') {
      const auto eq = s.find('=');
      if (eq == std::string::npos) continue;
      const std::string key = lower(trim(s.substr(1, eq - 1))), val = trim(s.substr(eq + 1));
      if (key == "units") {
        p.units = val;
      } else if (key == "dt" || key == "dt_s") {
        if (!parse_double(val, dt_key))
          throw InputError(file, fmt::format("line {} (dt)", ln.number), fmt::format("'{}'", val), "a time step in s");
        have_dt_key = true;
      } else if (key == "component") {
        p.component = val;
      }
      continue;
    }
    const auto tk = tokens(s);
    if (rows.empty() && header.empty() && !looks_numeric(tk[0])) {
      header = tk;
      header_line = ln.number;
      continue;
    }
    std::vector<double> r;
    for (const auto& t : tk) r.push_back(value_at(file, ln, t, "number"));
    if (!rows.empty() && r.size() != rows.front().size())
      throw InputError(file, fmt::format("line {}", ln.number), fmt::format("{} column(s)", r.size()),
                       fmt::format("{} columns like the first data row", rows.front().size()));
    rows.push_back(std::move(r));
    line_of.push_back(ln.number);
  }
  if (rows.empty())
    throw InputError(file, "", "no data rows", "rows of 'time,accel' or one acceleration value a row");
  const size_t ncol = rows.front().size();
  int tcol = -1, acol = -1;
  if (!header.empty()) {
    if (header.size() != ncol)
      throw InputError(file, fmt::format("line {} (header)", header_line),
                       fmt::format("{} names for {} columns", header.size(), ncol), "one name per column");
    for (size_t c = 0; c < header.size(); ++c) {
      const std::string h = lower(header[c]);
      if (tcol < 0 && (h == "t" || h.rfind("time", 0) == 0)) tcol = int(c);
      else if (acol < 0 && (h == "a" || h.rfind("acc", 0) == 0)) acol = int(c);
    }
    if (acol < 0)
      throw InputError(file, fmt::format("line {} (header)", header_line), "no acceleration column",
                       "a column named accel... (e.g. accel_m_per_s2, accel_gal, accel_g)");
    const std::string h = lower(header[size_t(acol)]);
    std::string suffix_units;
    auto ends = [&](const std::string& suf) { return h.size() >= suf.size() && h.compare(h.size() - suf.size(), suf.size(), suf) == 0; };
    if (ends("_m_per_s2") || ends("_mps2") || ends("_m/s2") || ends("[m/s2]")) suffix_units = "m/s2";
    else if (ends("_gal") || ends("_cm_per_s2") || ends("[gal]")) suffix_units = "gal";
    else if (ends("_g") || ends("[g]")) suffix_units = "g";
    if (!suffix_units.empty()) {
      if (!p.units.empty() && canonical_units(p.units, file) != suffix_units)
        throw InputError(file, fmt::format("line {} (header)", header_line),
                         fmt::format("column '{}' says {}, the units key says {}", header[size_t(acol)], suffix_units, p.units),
                         "one unit");
      if (p.units.empty()) p.units = suffix_units;
    }
  } else {
    if (ncol == 1) acol = 0;
    else tcol = 0, acol = 1;
  }
  for (const auto& r : rows) p.values.push_back(r[size_t(acol)]);
  if (tcol >= 0) {
    std::vector<double> t;
    for (const auto& r : rows) t.push_back(r[size_t(tcol)]);
    p.dt = uniform_dt(file, t, line_of);
    if (have_dt_key && std::fabs(p.dt - dt_key) > 1e-3 * dt_key)
      throw InputError(file, "dt", fmt::format("the dt key says {:.6g} s, the time column steps by {:.6g} s", dt_key, p.dt),
                       "the same step in both");
  } else {
    if (!have_dt_key)
      throw InputError(file, "dt", "no time column and no '# dt = <s>' line", "a time column or a dt key");
    p.dt = dt_key;
  }
  if (p.values.size() < 2) throw InputError(file, "", "fewer than 2 samples", "an accelerogram");
  check_dt(file, "dt", p.dt);
  if (p.units.empty())
    throw InputError(file, "units", "no units: no '# units = ...' line and no unit suffix on the accel column",
                     "'# units = m/s2 | gal | g'");
  return p;
}

std::string detect_format(const std::string& file, const std::vector<Line>& lines) {
  const std::string ext = lower(std::filesystem::path(file).extension().string());
  if (ext == ".csv") return "csv";
  if (ext == ".at2") return "at2";
  if (lines.empty()) return "";
  if (upper(lines[0].text).find("PEER") != std::string::npos) return "at2";
  if (lines.size() >= 4 && upper(lines[3].text).find("NPTS") != std::string::npos) return "at2";
  long n;
  double dt;
  if (npts_dt_line(lines[0].text, n, dt)) return "deepsoil";
  if (lines.size() >= 2 && npts_dt_line(lines[1].text, n, dt)) return "eqsig";
  if (trim(lines[0].text).rfind("#", 0) == 0) return "csv";
  return "";
}

}  // namespace

std::string canonical_units(const std::string& units, const std::string& file) {
  std::string u = lower(trim(units));
  u.erase(std::remove(u.begin(), u.end(), ' '), u.end());
  if (u == "m/s2" || u == "m/s^2" || u == "m/s²" || u == "mps2" || u == "m_per_s2" || u == "m/s/s") return "m/s2";
  if (u == "gal" || u == "cm/s2" || u == "cm/s^2" || u == "cm/s²" || u == "cm/s/s") return "gal";
  if (u == "g") return "g";
  throw InputError(file, "units", fmt::format("'{}'", units), "m/s2, gal or g");
}

double units_to_m_per_s2(const std::string& units, const std::string& file) {
  const std::string u = canonical_units(units, file);
  if (u == "m/s2") return 1.0;
  if (u == "gal") return 0.01;
  return kGravity;
}

MotionRecord parse_motion(const std::string& text, const std::filesystem::path& path, const std::string& format,
                          const std::string& units) {
  const std::string file = path.string();
  std::vector<Line> lines = split_lines(text);
  while (!lines.empty() && is_blank(lines.back().text)) lines.pop_back();
  if (lines.empty()) throw InputError(file, "", "the file is empty", "an accelerogram");
  std::string fmt_name = lower(format);
  if (fmt_name == "auto") {
    fmt_name = detect_format(file, lines);
    if (fmt_name.empty())
      throw InputError(file, "line 1", fmt::format("'{}': format not recognised", trim(lines[0].text)),
                       "PEER AT2, eqsig ('name' / 'NPTS dt' / values), DEEPSOIL ('NPTS dt' / time accel) or CSV "
                       "(or name it with --format)");
  }
  Parsed p;
  if (fmt_name == "at2") p = parse_at2(file, lines);
  else if (fmt_name == "eqsig") p = parse_eqsig(file, lines);
  else if (fmt_name == "deepsoil") p = parse_deepsoil(file, lines);
  else if (fmt_name == "csv") p = parse_csv(file, lines);
  else throw InputError(file, "format", fmt::format("'{}'", format), "auto, at2, eqsig, deepsoil or csv");

  std::string file_units = p.units.empty() ? std::string() : canonical_units(p.units, file);
  if (file_units.empty() && p.format == "deepsoil") file_units = "g";  // DEEPSOIL input motions are in g
  std::string use = file_units;
  if (lower(units) != "auto") {
    const std::string given = canonical_units(units, file);
    if (!file_units.empty() && !p.units.empty() && given != file_units)
      throw InputError(file, "units", fmt::format("the file states {}, the caller says {}", file_units, given),
                       "matching units (leave units as auto to use the file's)");
    use = given;
  }
  if (use.empty())
    throw InputError(file, "units",
                     fmt::format("the {} file does not state its units", p.format),
                     "units given by the case or the command line (m/s2, gal or g)");
  MotionRecord rec;
  rec.file = path;
  rec.format = p.format;
  rec.units = use;
  rec.component = p.component;
  rec.dt = p.dt;
  const double f = units_to_m_per_s2(use, file);
  rec.acc.resize(p.values.size());
  double pga = 0;
  for (size_t i = 0; i < p.values.size(); ++i) {
    rec.acc[i] = p.values[i] * f;
    pga = std::max(pga, std::fabs(rec.acc[i]));
  }
  if (pga == 0) throw InputError(file, "values", "every acceleration value is zero", "a record with motion");
  if (pga < 1e-3 || pga > 50.0) {
    std::string fits;
    for (const char* u : {"m/s2", "gal", "g"}) {
      const double pu = pga / f * units_to_m_per_s2(u);
      if (pu >= 1e-3 && pu <= 50.0) fits += std::string(fits.empty() ? "" : " or ") + u;
    }
    throw InputError(file, "units",
                     fmt::format("PGA {:.6g} {} = {:.6g} m/s² is implausible for a ground motion{}", pga / f, use, pga,
                                 fits.empty() ? std::string() : "; the magnitude fits " + fits),
                     "units whose PGA lies within 1e-3..50 m/s²");
  }
  return rec;
}

MotionRecord read_motion(const std::filesystem::path& file, const std::string& format, const std::string& units) {
  // a FIFO, a device or a folder is refused before it is opened (reading one would hang), a huge file before it is read
  return parse_motion(read_input_file(file, "ground-motion file", kMaxMotionFileBytes, "a ground-motion file"), file, format,
                      units);
}

// ---------------------------------------------------------------------------------------------
// Measures

std::vector<double> cumulative_arias(const std::vector<double>& acc, double dt) {
  std::vector<double> c(acc.size(), 0.0);
  const double k = M_PI / (2.0 * kGravity);
  for (size_t i = 1; i < acc.size(); ++i)
    c[i] = c[i - 1] + k * 0.5 * dt * (acc[i - 1] * acc[i - 1] + acc[i] * acc[i]);
  return c;
}

size_t max_arias_window_start(const std::vector<double>& acc, double dt, size_t n_window) {
  if (n_window >= acc.size()) return 0;
  const auto c = cumulative_arias(acc, dt);
  size_t best = 0;
  double best_v = -1;
  for (size_t s = 0; s + n_window <= acc.size(); ++s) {
    const double v = c[s + n_window - 1] - c[s];
    if (v > best_v) best_v = v, best = s;
  }
  return best;
}

static double crossing_time(const std::vector<double>& c, double level, double dt) {
  for (size_t i = 1; i < c.size(); ++i)
    if (c[i] >= level) {
      const double f = c[i] > c[i - 1] ? (level - c[i - 1]) / (c[i] - c[i - 1]) : 0.0;
      return dt * (double(i - 1) + f);
    }
  return dt * double(c.size() - 1);
}

std::vector<double> fourier_amplitude(const std::vector<double>& acc, double dt, size_t kmax) {
  // Bluestein: k n = (k² + n² − (k − n)²) / 2 turns the N-point DFT into a convolution with the chirp
  // w_m = e^{iπ m²/N}, done by radix-2 FFTs of length M ≥ 2N − 1 (GSL): O(N log N) for any N, the bins
  // exactly those of the N-point DFT. m² is reduced mod 2N in integers so the chirp's phase stays exact.
  const size_t n = acc.size();
  std::vector<double> amp(kmax + 1, 0.0);
  if (n == 0 || kmax == 0) return amp;
  size_t M = 1;
  while (M < 2 * n - 1) M <<= 1;
  std::vector<std::complex<double>> w(n);
  const unsigned long long two_n = 2ULL * n;
  for (size_t m = 0; m < n; ++m) {
    const unsigned long long q = (static_cast<unsigned long long>(m) * m) % two_n;
    const double ph = M_PI * double(q) / double(n);
    w[m] = {std::cos(ph), std::sin(ph)};
  }
  std::vector<double> A(2 * M, 0.0), B(2 * M, 0.0);  // packed complex arrays
  for (size_t m = 0; m < n; ++m) {
    const std::complex<double> v = acc[m] * std::conj(w[m]);
    A[2 * m] = v.real();
    A[2 * m + 1] = v.imag();
    B[2 * m] = w[m].real();
    B[2 * m + 1] = w[m].imag();
    if (m > 0) {
      B[2 * (M - m)] = w[m].real();
      B[2 * (M - m) + 1] = w[m].imag();
    }
  }
  gsl_fft_complex_radix2_forward(A.data(), 1, M);
  gsl_fft_complex_radix2_forward(B.data(), 1, M);
  for (size_t i = 0; i < M; ++i) {
    const std::complex<double> c = std::complex<double>(A[2 * i], A[2 * i + 1]) * std::complex<double>(B[2 * i], B[2 * i + 1]);
    A[2 * i] = c.real();
    A[2 * i + 1] = c.imag();
  }
  gsl_fft_complex_radix2_inverse(A.data(), 1, M);  // normalised by 1/M
  for (size_t k = 1; k <= kmax && k < n; ++k)
    amp[k] = std::abs(std::conj(w[k]) * std::complex<double>(A[2 * k], A[2 * k + 1])) * dt;
  return amp;
}

MotionStats motion_stats(const std::vector<double>& acc, double dt) {
  MotionStats s;
  s.dt = dt;
  s.npts = acc.size();
  s.duration_s = acc.empty() ? 0 : dt * double(acc.size() - 1);
  for (size_t i = 0; i < acc.size(); ++i)
    if (std::fabs(acc[i]) > s.pga_m_per_s2) {
      s.pga_m_per_s2 = std::fabs(acc[i]);
      s.pga_signed = acc[i];
      s.t_pga_s = dt * double(i);
    }
  std::vector<double> v, d;
  integrate_motion(acc, dt, v, d);
  for (size_t i = 0; i < v.size(); ++i) {
    s.pgv_m_per_s = std::max(s.pgv_m_per_s, std::fabs(v[i]));
    s.pgd_m = std::max(s.pgd_m, std::fabs(d[i]));
  }
  const auto c = cumulative_arias(acc, dt);
  if (!c.empty()) {
    s.arias_m_per_s = c.back();
    s.t5_s = crossing_time(c, 0.05 * c.back(), dt);
    s.t95_s = crossing_time(c, 0.95 * c.back(), dt);
    s.d5_95_s = s.t95_s - s.t5_s;
  }
  // Fourier amplitude |Σ a_i e^{-2πi k i / N}| dt at the bins f_k = k / (N dt), 0 < f_k <= min(50 Hz, Nyquist).
  const size_t n = acc.size();
  if (n >= 4) {
    const double df = 1.0 / (double(n) * dt);
    const size_t kmax = std::min(n / 2, size_t(std::min(50.0, 0.5 / dt) / df));
    const std::vector<double> amp = fourier_amplitude(acc, dt, kmax);
    size_t kb = 1;
    for (size_t k = 1; k <= kmax; ++k)
      if (amp[k] > amp[kb]) kb = k;
    s.f_peak_raw_hz = double(kb) * df;
    const long half = std::max(0L, long(std::lround(0.1 / df)));
    double best = -1;
    for (size_t k = 1; k <= kmax; ++k) {
      const long lo = std::max(1L, long(k) - half), hi = std::min(long(kmax), long(k) + half);
      double sum = 0;
      for (long j = lo; j <= hi; ++j) sum += amp[size_t(j)];
      const double m = sum / double(hi - lo + 1);
      if (m > best) best = m, s.f_peak_smooth_hz = double(k) * df;
    }
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Processing

void integrate_motion(const std::vector<double>& acc, double dt, std::vector<double>& vel, std::vector<double>& disp) {
  const size_t n = acc.size();
  vel.assign(n, 0.0);
  disp.assign(n, 0.0);
  for (size_t i = 0; i + 1 < n; ++i) {
    vel[i + 1] = vel[i] + 0.5 * dt * (acc[i] + acc[i + 1]);
    disp[i + 1] = disp[i] + dt * vel[i] + dt * dt * (2.0 * acc[i] + acc[i + 1]) / 6.0;
  }
}

namespace {

// Cosine (Tukey) taper weight: rises over [0, taper], falls over [T - taper, T].
double taper_weight(double t, double T, double taper) {
  if (taper <= 0) return 1.0;
  if (t < taper) return 0.5 * (1.0 - std::cos(M_PI * t / taper));
  if (t > T - taper) return 0.5 * (1.0 - std::cos(M_PI * (T - t) / taper));
  return 1.0;
}

}  // namespace

namespace {

// The spec's numbers and the record's length, before any processing.
void check_motion_spec(const MotionRecord& rec, const MotionSpec& spec, const std::string& file) {
  if (spec.polarity != 1 && spec.polarity != -1)
    throw InputError(file, "polarity", fmt::format("{}", spec.polarity), "+1 or -1");
  if (spec.baseline != "cubic" && spec.baseline != "none")
    throw InputError(file, "baseline", fmt::format("'{}'", spec.baseline), "cubic or none");
  if (!(spec.window_s >= 0) || !std::isfinite(spec.window_s))
    throw InputError(file, "window_s", fmt::format("{}", spec.window_s), "a window length >= 0 s (0 = whole record)");
  if (!(spec.scale_to_pga_m_per_s2 >= 0) || !std::isfinite(spec.scale_to_pga_m_per_s2))
    throw InputError(file, "scale_to_pga_m_per_s2", fmt::format("{}", spec.scale_to_pga_m_per_s2),
                     "a target PGA >= 0 m/s² (0 = no scaling)");
  if (spec.scale_to_pga_m_per_s2 > 0 && spec.scale != 1.0)
    throw InputError(file, "scale", fmt::format("scale = {} together with a target PGA", spec.scale),
                     "either a target PGA or a scale factor");
  if (!(spec.scale > 0) || !std::isfinite(spec.scale))
    throw InputError(file, "scale", fmt::format("{}", spec.scale), "a positive factor (use polarity to flip)");
  if (rec.acc.size() < 2 || !(rec.dt > 0)) throw InputError(file, "", "fewer than 2 samples", "an accelerogram");
  if (!std::isfinite(spec.window_start_s))
    throw InputError(file, "window_start_s", fmt::format("{}", spec.window_start_s), "a start >= 0 s, or -1 (maximum Arias intensity)");
  if (!(spec.taper_s >= 0) || !std::isfinite(spec.taper_s))
    throw InputError(file, "taper_s", fmt::format("{}", spec.taper_s), "a taper length >= 0 s");
  if (rec.acc.size() < kMinMotionSamples)
    throw InputError(file, "", fmt::format("a record of {} samples ({:g} s)", rec.acc.size(), rec.duration()),
                     fmt::format("an accelerogram of at least {} samples", kMinMotionSamples));

}

// 1. The window: the samples [i0, i0 + n) of the record covering window_s (given, of maximum Arias
// intensity, or the whole record), into `a`; its figures into P.
std::vector<double> take_window(const MotionRecord& rec, const MotionSpec& spec, const std::string& file, MotionProvenance& P) {
  // 1. Window: n samples covering window_s.
  const size_t N = rec.acc.size();
  size_t i0 = 0, n = N;
  if (spec.window_s > 0 && spec.window_s < rec.duration()) {
    n = size_t(std::llround(spec.window_s / rec.dt)) + 1;
    if (spec.window_start_s >= 0) {
      i0 = size_t(std::llround(spec.window_start_s / rec.dt));
      if (i0 + n > N)
        throw InputError(file, "window_start_s",
                         fmt::format("a {} s window from {} s runs past the record's end at {} s", spec.window_s,
                                     spec.window_start_s, rec.duration()),
                         fmt::format("a start between 0 and {} s", rec.duration() - spec.window_s));
      P.window_rule = "given";
    } else {
      i0 = max_arias_window_start(rec.acc, rec.dt, n);
      P.window_rule = "max_arias";
    }
  } else {
    if (spec.window_start_s > 0)
      throw InputError(file, "window_start_s", fmt::format("{} s with the whole record", spec.window_start_s),
                       "a window length shorter than the record");
    P.window_rule = "whole_record";
  }
  if (n < kMinMotionSamples)
    throw InputError(file, "window_s",
                     fmt::format("a {:g} s window holds {} samples (dt = {:g} s)", spec.window_s, n, rec.dt),
                     fmt::format("a window of at least {} samples ({:g} s), or 0 for the whole record", kMinMotionSamples,
                                 rec.dt * double(kMinMotionSamples - 1)));
  std::vector<double> a(rec.acc.begin() + long(i0), rec.acc.begin() + long(i0 + n));
  P.window_start_s = rec.dt * double(i0);
  P.window_length_s = rec.dt * double(n - 1);
  {
    const auto c = cumulative_arias(rec.acc, rec.dt);
    P.window_arias_fraction = c.back() > 0 ? (c[i0 + n - 1] - c[i0]) / c.back() : 0.0;
  }
  return a;
}

// 2–5. The cubic baseline correction of `a` in place: mean removal, a least-squares drift
// d(t) ≈ c2 t² + c3 t³, a cosine taper and the end closure (v(T) = d(T) = 0).
void baseline_cubic(std::vector<double>& a, double dt, const MotionSpec& spec, MotionProvenance& P) {
  const size_t n = a.size();
  const double T = dt * double(n - 1);
  std::vector<double> v, d;
  // 2. Mean removal.
  double mean = 0;
  for (double x : a) mean += x;
  mean /= double(n);
  for (double& x : a) x -= mean;
  // 3. Drift: least-squares fit d(t) ≈ c2 t² + c3 t³ (at rest at t = 0), in τ = t / T.
  integrate_motion(a, dt, v, d);
  double s4 = 0, s5 = 0, s6 = 0, r2 = 0, r3 = 0;
  for (size_t i = 0; i < n; ++i) {
    const double tau = double(i) / double(n - 1), t2 = tau * tau, t3 = t2 * tau;
    s4 += t2 * t2, s5 += t2 * t3, s6 += t3 * t3, r2 += d[i] * t2, r3 += d[i] * t3;
  }
  const double det = s4 * s6 - s5 * s5;
  const double C2 = (r2 * s6 - r3 * s5) / det, C3 = (s4 * r3 - s5 * r2) / det;
  P.drift_fit_c2 = C2 / (T * T);
  P.drift_fit_c3 = C3 / (T * T * T);
  for (size_t i = 0; i < n; ++i) a[i] -= 2.0 * P.drift_fit_c2 + 6.0 * P.drift_fit_c3 * (dt * double(i));
  // 4. Cosine taper at both ends.
  const double taper = std::min(std::max(spec.taper_s, 0.0), 0.25 * T);
  P.taper_s = taper;
  std::vector<double> w(n);
  for (size_t i = 0; i < n; ++i) w[i] = taper_weight(dt * double(i), T, taper);
  for (size_t i = 0; i < n; ++i) a[i] *= w[i];
  integrate_motion(a, dt, v, d);
  P.residual_end_velocity_after_fit_m_per_s = v.back();
  P.residual_end_displacement_after_fit_m = d.back();
  // 5. End closure: subtract w(t)(e0 + e1 τ) so that v(T) = d(T) = 0 under the same integration rule.
  std::vector<double> b0(n), b1(n), v0, d0, v1, d1;
  for (size_t i = 0; i < n; ++i) {
    b0[i] = w[i];
    b1[i] = w[i] * double(i) / double(n - 1);
  }
  integrate_motion(b0, dt, v0, d0);
  integrate_motion(b1, dt, v1, d1);
  const double D = v0.back() * d1.back() - v1.back() * d0.back();
  const double e0 = (v.back() * d1.back() - v1.back() * d.back()) / D;
  const double e1 = (v0.back() * d.back() - d0.back() * v.back()) / D;
  double peak = 0;
  for (size_t i = 0; i < n; ++i) {
    const double c = e0 * b0[i] + e1 * b1[i];
    a[i] -= c;
    peak = std::max(peak, std::fabs(c));
  }
  P.end_closure_peak_m_per_s2 = peak;
}

// 6. Scale (a factor, or to a target PGA) and polarity, in place.
void scale_motion(std::vector<double>& a, const MotionSpec& spec, MotionProvenance& P) {
  double pga = 0;
  for (double x : a) pga = std::max(pga, std::fabs(x));
  if (spec.scale_to_pga_m_per_s2 > 0) {
    P.scale_factor = spec.scale_to_pga_m_per_s2 / pga;
    P.scale_rule = "target_pga";
    P.target_pga_m_per_s2 = spec.scale_to_pga_m_per_s2;
  } else {
    P.scale_factor = spec.scale;
    P.scale_rule = "factor";
  }
  P.polarity = spec.polarity;
  const double f = P.scale_factor * double(spec.polarity);
  for (double& x : a) x *= f;

}

}  // namespace

ProcessedMotion process_record(const MotionRecord& rec, const MotionSpec& spec) {
  const std::string file = rec.file.string();
  check_motion_spec(rec, spec, file);
  ProcessedMotion m;
  m.dt = rec.dt;
  auto& P = m.provenance;
  P.file = file;
  P.format = rec.format;
  P.units = rec.units;
  P.component = rec.component;
  P.source_dt_s = rec.dt;
  P.source_npts = rec.acc.size();
  P.source_duration_s = rec.duration();
  const MotionStats src = motion_stats(rec.acc, rec.dt);
  P.source_pga_m_per_s2 = src.pga_m_per_s2;
  P.source_pga_signed_m_per_s2 = src.pga_signed;
  std::vector<double> a = take_window(rec, spec, file, P);
  P.baseline = spec.baseline;
  if (spec.baseline == "cubic") baseline_cubic(a, rec.dt, spec, P);
  scale_motion(a, spec, P);
  m.acc = std::move(a);
  integrate_motion(m.acc, m.dt, m.vel, m.disp);
  const MotionStats out = motion_stats(m.acc, m.dt);
  P.pga_m_per_s2 = out.pga_m_per_s2;
  P.pga_signed_m_per_s2 = out.pga_signed;
  P.t_pga_s = out.t_pga_s;
  P.pgv_m_per_s = out.pgv_m_per_s;
  P.pgd_m = out.pgd_m;
  P.residual_end_velocity_m_per_s = m.vel.back();
  P.residual_end_displacement_m = m.disp.back();
  // a degenerate record (all zeros scaled to a target, overflow) never leaves as NaN or inf samples
  for (const auto* v : {&m.acc, &m.vel, &m.disp})
    for (size_t i = 0; i < v->size(); ++i)
      if (!std::isfinite((*v)[i]))
        throw InputError(file, "", fmt::format("processing gives a non-finite {} at t = {:g} s (scale factor {:g})",
                                               v == &m.acc ? "acceleration" : v == &m.vel ? "velocity" : "displacement",
                                               m.dt * double(i), P.scale_factor),
                         "a record whose processing stays finite (a nonzero record; a sensible scale)");
  return m;
}

ProcessedMotion process_motion(const MotionSpec& spec) {
  const MotionRecord rec = read_motion(spec.file, spec.format, spec.units);
  return process_record(rec, spec);
}

double ProcessedMotion::accel_at(double t) const {
  if (acc.empty() || t < 0 || t > duration()) return 0.0;
  if (acc.size() == 1) return acc[0];
  const size_t i = std::min(size_t(t / dt), acc.size() - 2);
  const double tau = t - dt * double(i);
  return acc[i] + (acc[i + 1] - acc[i]) * tau / dt;
}

double ProcessedMotion::vel_at(double t) const {
  if (acc.size() < 2 || t <= 0) return 0.0;
  if (t >= duration()) return vel.back();
  const size_t i = std::min(size_t(t / dt), acc.size() - 2);
  const double tau = t - dt * double(i);
  return vel[i] + acc[i] * tau + (acc[i + 1] - acc[i]) * tau * tau / (2.0 * dt);
}

double ProcessedMotion::disp_at(double t) const {
  if (acc.size() < 2 || t <= 0) return 0.0;
  if (t >= duration()) return disp.back() + vel.back() * (t - duration());
  const size_t i = std::min(size_t(t / dt), acc.size() - 2);
  const double tau = t - dt * double(i);
  return disp[i] + vel[i] * tau + acc[i] * tau * tau / 2.0 + (acc[i + 1] - acc[i]) * tau * tau * tau / (6.0 * dt);
}

std::vector<double> ProcessedMotion::resample_accel(double step) const {
  if (!(step > 0) || !std::isfinite(step)) throw InputError("", "resample", fmt::format("step {} s", step), "a positive step");
  const double kd = std::floor(duration() / step + 1e-9);
  if (!(kd + 1 <= double(kMaxMotionSamples)))
    throw InputError("", "resample", fmt::format("a step of {:g} s gives {:.3g} samples over {:g} s", step, kd + 1, duration()),
                     fmt::format("at most {} samples", kMaxMotionSamples));
  std::vector<double> out;
  const size_t k = size_t(kd);
  out.reserve(k + 1);
  for (size_t i = 0; i <= k; ++i) out.push_back(accel_at(step * double(i)));
  return out;
}

// ---------------------------------------------------------------------------------------------
// Provenance output

namespace {
std::string json_str(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\', o += c;
    else if (c == '\n') o += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20) o += fmt::format("\\u{:04x}", int(c));
    else o += c;
  }
  return o + "\"";
}
std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : std::string("null"); }

std::vector<std::pair<std::string, std::string>> fields(const MotionProvenance& p) {
  return {
      {"file", json_str(p.file)},
      {"format", json_str(p.format)},
      {"source_units", json_str(p.units)},
      {"component", json_str(p.component)},
      {"source_dt_s", num(p.source_dt_s)},
      {"source_npts", fmt::format("{}", p.source_npts)},
      {"source_duration_s", num(p.source_duration_s)},
      {"source_pga_m_per_s2", num(p.source_pga_m_per_s2)},
      {"source_pga_signed_m_per_s2", num(p.source_pga_signed_m_per_s2)},
      {"window_rule", json_str(p.window_rule)},
      {"window_start_s", num(p.window_start_s)},
      {"window_length_s", num(p.window_length_s)},
      {"window_arias_fraction", num(p.window_arias_fraction)},
      {"baseline", json_str(p.baseline)},
      {"taper_s", num(p.taper_s)},
      {"drift_fit_c2_m_per_s2", num(p.drift_fit_c2)},
      {"drift_fit_c3_m_per_s3", num(p.drift_fit_c3)},
      {"residual_end_velocity_after_fit_m_per_s", num(p.residual_end_velocity_after_fit_m_per_s)},
      {"residual_end_displacement_after_fit_m", num(p.residual_end_displacement_after_fit_m)},
      {"end_closure_peak_m_per_s2", num(p.end_closure_peak_m_per_s2)},
      {"scale_rule", json_str(p.scale_rule)},
      {"target_pga_m_per_s2", num(p.target_pga_m_per_s2)},
      {"scale_factor", num(p.scale_factor)},
      {"polarity", fmt::format("{}", p.polarity)},
      {"pga_m_per_s2", num(p.pga_m_per_s2)},
      {"pga_signed_m_per_s2", num(p.pga_signed_m_per_s2)},
      {"t_pga_s", num(p.t_pga_s)},
      {"pgv_m_per_s", num(p.pgv_m_per_s)},
      {"pgd_m", num(p.pgd_m)},
      {"residual_end_velocity_m_per_s", num(p.residual_end_velocity_m_per_s)},
      {"residual_end_displacement_m", num(p.residual_end_displacement_m)},
      {"stand_in", p.stand_in ? "true" : "false"},
      {"stand_in_for", json_str(p.stand_in_for)},
  };
}
}  // namespace

std::string to_json(const MotionProvenance& p, int indent) {
  const std::string pad(size_t(std::max(indent, 0)), ' ');
  std::string o = "{\n";
  const auto f = fields(p);
  for (size_t i = 0; i < f.size(); ++i)
    o += pad + json_str(f[i].first) + ": " + f[i].second + (i + 1 < f.size() ? ",\n" : "\n");
  return o + "}";
}

std::string to_comment_lines(const MotionProvenance& p) {
  std::string o;
  for (const auto& [k, v] : fields(p)) {
    std::string val = v;
    if (val.size() >= 2 && val.front() == '"') val = val.substr(1, val.size() - 2);
    o += "# " + k + " = " + val + "\n";
  }
  return o;
}

std::string motion_csv(const ProcessedMotion& m) {
  std::string o = to_comment_lines(m.provenance);
  o += "# units = m/s2\n";
  o += fmt::format("# dt = {:.17g}\n", m.dt);
  o += "time_s,accel_m_per_s2,vel_m_per_s,disp_m\n";
  for (size_t i = 0; i < m.acc.size(); ++i)
    o += fmt::format("{:.10g},{:.12g},{:.12g},{:.12g}\n", m.dt * double(i), m.acc[i], m.vel[i], m.disp[i]);
  return o;
}

}  // namespace ryudo::io
