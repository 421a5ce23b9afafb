#include "coupling/piles.hpp"

namespace ryudo::coupling {

std::unique_ptr<RunExtension> make_piles(const Plan& plan) {
  if (plan.cs->table_names("piles").empty()) return nullptr;
  plan.cs->fail("piles", "piles are not built in this version yet", "a case without [piles.*]");
}

}  // namespace ryudo::coupling
