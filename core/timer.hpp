#pragma once
// Per-phase wall-clock timers.
#include <chrono>
#include <map>
#include <string>

namespace ryudo {

class Stopwatch {
 public:
  Stopwatch() : t0_(clock::now()) {}
  double seconds() const { return std::chrono::duration<double>(clock::now() - t0_).count(); }
  void reset() { t0_ = clock::now(); }

 private:
  using clock = std::chrono::steady_clock;
  clock::time_point t0_;
};

// Accumulates wall time per named phase.
class PhaseTimers {
 public:
  class Scope {
   public:
    Scope(PhaseTimers& t, std::string name) : t_(t), name_(std::move(name)) {}
    ~Scope() { t_.add(name_, sw_.seconds()); }

   private:
    PhaseTimers& t_;
    std::string name_;
    Stopwatch sw_;
  };
  Scope scope(std::string name) { return Scope(*this, std::move(name)); }
  void add(const std::string& name, double s) { totals_[name] += s; }
  const std::map<std::string, double>& totals() const { return totals_; }

 private:
  std::map<std::string, double> totals_;
};

}  // namespace ryudo
