#pragma once
// Verification rows: measured value, reference, error, tolerance, status; printed as a table and
// written to <out>/verification/summary.csv with the header
//   case,quantity,measured,reference,rel_error,tolerance,status
// Each verification NAME rewrites its own rows (case == NAME or starting with "NAME/") atomically.
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace ryudo::verification {

enum class Status { PASS, WARN, FAIL, INFO };
const char* to_string(Status s);

struct Row {
  std::string case_name;
  std::string quantity;  // a quantity ending in "[abs]" carries an absolute error in rel_error
  double measured = 0, reference = 0, rel_error = 0, tolerance = 0;
  Status status = Status::INFO;
};

class Report {
 public:
  explicit Report(std::string name) : name_(std::move(name)) {}
  const std::string& name() const { return name_; }

  // Relative check: |m - r| / |r| (|m - r| when |r| == 0) against tol; WARN above warn_tol when given.
  const Row& check(const std::string& case_name, const std::string& quantity, double measured,
                   double reference, double tol, double warn_tol = -1);
  // Absolute check: |m - r| against tol (the quantity gets an "[abs]" suffix).
  const Row& check_abs(const std::string& case_name, const std::string& quantity, double measured,
                       double reference, double tol);
  // A boolean condition (e.g. an inequality between two results): PASS or FAIL, measured/reference shown.
  const Row& check_true(const std::string& case_name, const std::string& quantity, bool ok,
                        double measured, double reference);
  // Report only.
  const Row& info(const std::string& case_name, const std::string& quantity, double measured,
                  double reference = std::numeric_limits<double>::quiet_NaN());
  void add(Row row);

  const std::vector<Row>& rows() const { return rows_; }
  int failures() const;
  void print() const;  // a fixed-width table on stdout

 private:
  std::string name_;
  std::vector<Row> rows_;
};

// Replaces the rows of `report.name()` in <out_dir>/verification/summary.csv (atomically).
void write_summary(const std::filesystem::path& out_dir, const Report& report);

// A named verification case. Registered at static-initialisation time with VerifyRegistrar.
struct Case {
  std::string name, description;
  std::function<void(Report&)> run;
};
std::vector<Case>& registry();
struct VerifyRegistrar {
  VerifyRegistrar(std::string name, std::string description, std::function<void(Report&)> run);
};

}  // namespace ryudo::verification
