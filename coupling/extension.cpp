#include "coupling/extension.hpp"

#include "coupling/piles.hpp"

namespace ryudo::coupling {

std::vector<std::unique_ptr<RunExtension>> make_extensions(const Plan& plan) {
  std::vector<std::unique_ptr<RunExtension>> v;
  if (auto p = make_piles(plan)) v.push_back(std::move(p));
  return v;
}

}  // namespace ryudo::coupling
