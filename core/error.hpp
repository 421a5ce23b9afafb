#pragma once
// Errors with context: every error names where (file, key or line), what was found and what was
// expected, and carries the process exit code it maps to.
#include <stdexcept>
#include <string>

namespace ryudo {

enum class ExitCode : int { ok = 0, check_failed = 1, bad_input = 2, unstable = 3 };

class Error : public std::runtime_error {
 public:
  Error(ExitCode code, std::string message) : std::runtime_error(std::move(message)), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

// Bad input found before the run: "<file>: <where>: <found>; expected <expected>".
class InputError : public Error {
 public:
  InputError(const std::string& file, const std::string& where, const std::string& found,
             const std::string& expected)
      : Error(ExitCode::bad_input, compose(file, where, found, expected)) {}
  explicit InputError(const std::string& message) : Error(ExitCode::bad_input, message) {}

 private:
  static std::string compose(const std::string& file, const std::string& where,
                             const std::string& found, const std::string& expected) {
    std::string s = file.empty() ? std::string() : file + ": ";
    if (!where.empty()) s += where + ": ";
    s += found;
    if (!expected.empty()) s += "; expected " + expected;
    return s;
  }
};

// The simulation became unstable during a run.
class UnstableError : public Error {
 public:
  explicit UnstableError(const std::string& message) : Error(ExitCode::unstable, message) {}
};

}  // namespace ryudo
