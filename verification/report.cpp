#include "verification/report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/atomic_file.hpp"

namespace ryudo::verification {

const char* to_string(Status s) {
  switch (s) {
    case Status::PASS: return "PASS";
    case Status::WARN: return "WARN";
    case Status::FAIL: return "FAIL";
    case Status::INFO: return "INFO";
  }
  return "?";
}

const Row& Report::check(const std::string& c, const std::string& q, double m, double r, double tol,
                         double warn_tol) {
  Row row{c, q, m, r, 0, tol, Status::PASS};
  const double d = std::fabs(m - r);
  row.rel_error = r != 0 ? d / std::fabs(r) : d;
  if (!std::isfinite(row.rel_error) || row.rel_error > tol)
    row.status = Status::FAIL;
  else if (warn_tol >= 0 && row.rel_error > warn_tol)
    row.status = Status::WARN;
  rows_.push_back(row);
  return rows_.back();
}

const Row& Report::check_abs(const std::string& c, const std::string& q, double m, double r, double tol) {
  Row row{c, q + " [abs]", m, r, std::fabs(m - r), tol, Status::PASS};
  if (!std::isfinite(row.rel_error) || row.rel_error > tol) row.status = Status::FAIL;
  rows_.push_back(row);
  return rows_.back();
}

const Row& Report::check_true(const std::string& c, const std::string& q, bool ok, double m, double r) {
  rows_.push_back(Row{c, q, m, r, std::numeric_limits<double>::quiet_NaN(),
                      std::numeric_limits<double>::quiet_NaN(), ok ? Status::PASS : Status::FAIL});
  return rows_.back();
}

const Row& Report::info(const std::string& c, const std::string& q, double m, double r) {
  const double rel = std::isfinite(r) && r != 0 ? std::fabs(m - r) / std::fabs(r)
                                                 : std::numeric_limits<double>::quiet_NaN();
  rows_.push_back(Row{c, q, m, r, rel, std::numeric_limits<double>::quiet_NaN(), Status::INFO});
  return rows_.back();
}

void Report::add(Row row) { rows_.push_back(std::move(row)); }

int Report::failures() const {
  int n = 0;
  for (const auto& r : rows_) n += r.status == Status::FAIL;
  return n;
}

static std::string num(double v) {
  if (std::isnan(v)) return "";
  return fmt::format("{:.9g}", v);
}

void Report::print() const {
  fmt::print("{:<34} {:<40} {:>15} {:>15} {:>10} {:>9} {}\n", "case", "quantity", "measured",
             "reference", "error", "tol", "status");
  for (const auto& r : rows_) {
    fmt::print("{:<34} {:<40} {:>15} {:>15} {:>10} {:>9} {}\n", r.case_name, r.quantity,
               num(r.measured), num(r.reference),
               std::isnan(r.rel_error) ? std::string("-") : fmt::format("{:.3e}", r.rel_error),
               std::isnan(r.tolerance) ? std::string("-") : fmt::format("{:.1e}", r.tolerance),
               to_string(r.status));
  }
}

static std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

static std::string first_field(const std::string& line) {
  if (line.empty() || line[0] != '"') return line.substr(0, line.find(','));
  std::string out;
  for (size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '"') {
      if (i + 1 < line.size() && line[i + 1] == '"') { out += '"'; ++i; } else break;
    } else out += line[i];
  }
  return out;
}

void write_summary(const std::filesystem::path& out_dir, const Report& report) {
  static const char* kHeader = "case,quantity,measured,reference,rel_error,tolerance,status";
  const auto path = out_dir / "verification" / "summary.csv";
  std::ostringstream out;
  out << kHeader << '\n';
  const std::string& n = report.name();
  std::ifstream in(path);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (first) { first = false; continue; }
    const std::string c = first_field(line);
    if (c == n || c.rfind(n + "/", 0) == 0) continue;
    if (!line.empty()) out << line << '\n';
  }
  for (const auto& r : report.rows())
    out << csv_field(r.case_name) << ',' << csv_field(r.quantity) << ',' << num(r.measured) << ','
        << num(r.reference) << ',' << num(r.rel_error) << ',' << num(r.tolerance) << ','
        << to_string(r.status) << '\n';
  write_file_atomic(path, out.str());
}

std::vector<Case>& registry() {
  static std::vector<Case> cases;
  return cases;
}

VerifyRegistrar::VerifyRegistrar(std::string name, std::string description,
                                 std::function<void(Report&)> run) {
  registry().push_back(Case{std::move(name), std::move(description), std::move(run)});
}

}  // namespace ryudo::verification
