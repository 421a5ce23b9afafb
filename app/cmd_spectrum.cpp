// ryudo spectrum FILE [--damping 0.05] [--periods P1,P2,...|FILE] [-o OUT.csv] [--png OUT.png]
// Nigam–Jennings response spectrum of a record (raw as read; process it first with `ryudo motion
// process` to get the spectrum of a windowed, scaled base motion). CSV columns: period_s,
// psa_m_per_s2, psa_g, sd_m, sv_m_per_s, sa_abs_m_per_s2. The PNG is drawn by tools/fig_spectra.py.
#include <fmt/format.h>

#include <cstdlib>
#include <fstream>

#include "app/commands.hpp"
#include "app/python_tool.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "io/motion.hpp"
#include "io/motion_spectrum.hpp"

namespace {
struct Opts {
  std::string file, format = "auto", units = "auto", periods, out, png, label;
  double damping = 0.05;
};
Opts o;

std::vector<double> parse_periods(const std::string& text) {
  std::vector<double> p;
  std::string where = "--periods";
  std::string src = text;
  if (std::filesystem::is_regular_file(text)) {
    where = text;
    src.clear();
    std::ifstream in(text);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      const auto c = line.find_first_not_of(" \t");
      if (c == std::string::npos || line[c] == '#') continue;
      const std::string first = line.substr(c, line.find_first_of(", \t\r", c) - c);
      char* e = nullptr;
      const double v = std::strtod(first.c_str(), &e);
      if (e == first.c_str()) {
        if (p.empty() && n == 1) continue;  // header row
        throw ryudo::InputError(text, fmt::format("line {}", n), fmt::format("'{}'", first), "a period in s");
      }
      p.push_back(v);
    }
  } else {
    size_t pos = 0;
    while (pos <= src.size()) {
      const size_t e = src.find(',', pos);
      const std::string tok = src.substr(pos, e == std::string::npos ? std::string::npos : e - pos);
      char* end = nullptr;
      const double v = std::strtod(tok.c_str(), &end);
      if (tok.empty() || *end != '\0')
        throw ryudo::InputError("", where, fmt::format("'{}' is neither a file nor a number", tok),
                                "P1,P2,... in s, or a file with one period a line");
      p.push_back(v);
      if (e == std::string::npos) break;
      pos = e + 1;
    }
  }
  for (double v : p)
    if (!(v >= ryudo::io::kMinPeriod && v <= ryudo::io::kMaxPeriod))
      throw ryudo::InputError("", where, fmt::format("period {:g} s", v),
                              fmt::format("periods within [{:g}, {:g}] s", ryudo::io::kMinPeriod, ryudo::io::kMaxPeriod));
  if (p.size() > 100000) throw ryudo::InputError("", where, fmt::format("{} periods", p.size()), "at most 100000 periods");
  if (p.empty()) throw ryudo::InputError("", where, "no periods", "at least one period");
  return p;
}

int run() {
  using namespace ryudo::io;
  // every argument checked before any work: the figure's folder must exist (not a Python traceback later)
  if (!o.png.empty()) {
    const auto dir = std::filesystem::absolute(o.png).parent_path();
    if (!std::filesystem::is_directory(dir))
      throw ryudo::InputError("", "--png", fmt::format("the folder '{}' does not exist", dir.string()),
                              "a PNG path in an existing folder");
  }
  const auto rec = read_motion(o.file, o.format, o.units);
  if (!(o.damping >= 0 && o.damping < 1))
    throw ryudo::InputError("", "--damping", fmt::format("{}", o.damping), "a damping ratio in [0, 1), e.g. 0.05");
  const auto periods = o.periods.empty() ? log_periods(0.01, 10.0, 121) : parse_periods(o.periods);
  const auto s = response_spectrum(rec.acc, rec.dt, periods, o.damping);
  std::string out = o.out;
  if (out.empty())
    out = (std::filesystem::path(ryudo::app::default_out_dir()) / "spectra" /
           fmt::format("{}_{:g}pct.csv", rec.file.stem().string(), 100 * o.damping))
              .string();
  const std::string label = o.label.empty() ? rec.file.stem().string() : o.label;
  std::string comments = fmt::format("# file = {}\n# component = {}\n# label = {}\n# dt = {}\n", rec.file.string(),
                                     rec.component, label, rec.dt);
  ryudo::write_file_atomic(out, spectrum_csv(s, o.damping, comments));
  const auto st = motion_stats(rec.acc, rec.dt);
  size_t jmax = 0;
  for (size_t j = 0; j < s.size(); ++j)
    if (s[j].psa_m_per_s2 > s[jmax].psa_m_per_s2) jmax = j;
  fmt::print("spectrum      {} periods {:g}-{:g} s, damping {:g}\n", s.size(), periods.front(), periods.back(),
             o.damping);
  fmt::print("PGA           {:.6g} m/s2; peak PSA {:.6g} m/s2 ({:.4g} g) at T = {:.4g} s\n", st.pga_m_per_s2,
             s[jmax].psa_m_per_s2, s[jmax].psa_m_per_s2 / kGravity, s[jmax].period_s);
  fmt::print("wrote         {}\n", out);
  if (!o.png.empty()) {
    const auto script = fig_spectra_script();
    // no shell: the paths reach Python as arguments, whatever characters they hold
    const int rc = ryudo::app::run_python("/usr/bin/python3", script, {"--out", o.png, out}, "python3 with matplotlib");
    if (rc != 0) {
      ryudo::log::error("the figure script failed (exit {}): {} --out {} {}", rc, script.string(), o.png, out);
      return 1;
    }
    fmt::print("wrote         {}\n", o.png);
  }
  return 0;
}

ryudo::app::CommandRegistrar reg("spectrum", [](CLI::App& root) {
  auto* sub = root.add_subcommand("spectrum", "response spectrum (Nigam-Jennings): PSA, S_d, S_v, peak absolute acceleration");
  sub->add_option("file", o.file, "ground-motion file (AT2, eqsig, DEEPSOIL, CSV)")->required();
  sub->add_option("--format", o.format, "auto | at2 | eqsig | deepsoil | csv")->capture_default_str();
  sub->add_option("--units", o.units, "auto (the file's) | m/s2 | gal | g")->capture_default_str();
  sub->add_option("--damping", o.damping, "damping ratio")->capture_default_str();
  sub->add_option("--periods", o.periods, "P1,P2,... in s, or a file with one period a line (default: 121 log-spaced, 0.01-10 s)");
  sub->add_option("-o,--out", o.out, "output CSV (default: <out>/spectra/<name>_<damping>pct.csv)");
  sub->add_option("--png", o.png, "also draw the spectrum to this PNG (tools/fig_spectra.py)");
  sub->add_option("--label", o.label, "legend label (default: the file name)");
  return []() -> int { return run(); };
});
}  // namespace
