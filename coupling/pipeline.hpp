#pragma once
// The run loop of `ryudo run`: pack → settle → shake, with recorders and the output contract of
// docs/outputs.md.
#include <filesystem>
#include <string>

#include <functional>

#include "io/case.hpp"
#include "io/json.hpp"

namespace ryudo::coupling {

struct RunOptions {
  std::filesystem::path out_root = "out";
  int threads = 0;       // 0: the case's run.threads (0 there: all cores)
  double t_end = -1;     // > 0: shake only this long (a shortened run)
  // Called with the summary before it is written (the app adds the Table 4 class here).
  std::function<void(io::JsonObject&)> on_summary;
};

// Runs the case; returns the process exit code. Throws ryudo::Error for bad input (2) and
// instability (3).
int run_case(const io::CaseFile& cs, const RunOptions& opt);

}  // namespace ryudo::coupling
