#include "coupling/extension.hpp"

#include "coupling/improve.hpp"
#include "coupling/piles.hpp"

namespace ryudo::coupling {

std::vector<std::unique_ptr<RunExtension>> make_extensions(const Plan& plan) {
  std::vector<std::unique_ptr<RunExtension>> v;
  if (auto p = make_piles(plan)) v.push_back(std::move(p));
  if (auto p = make_improve(plan)) v.push_back(std::move(p));  // after the piles: the zones take the seated soil
  return v;
}

}  // namespace ryudo::coupling
