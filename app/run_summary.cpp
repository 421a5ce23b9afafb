#include "app/commands.hpp"
#include <variant>

#include "io/case.hpp"
#include "io/json.hpp"
#include "verification/slip/run_slip.hpp"
#include "verification/table4.hpp"

namespace ryudo::app {

void add_run_summary(const io::CaseFile& cs, const io::Geometry& geometry, const std::filesystem::path& dir,
                     io::JsonObject& j) {
  verification::sliprun::add_to_run_summary(cs, dir, j, &geometry);
  for (const auto& [k, v] : j.items())
    if (k == "crest_settlement_over_H")
      if (const double* r = std::get_if<double>(&v)) {
        verification::table4::add_settlement(j, *r);
        return;
      }
}

}  // namespace ryudo::app
