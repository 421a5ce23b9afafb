// Model operations on the effective-stress contact laws that are not part of the step: the
// drained switch used by the Iwan equilibrium stage (docs/effective-stress.md §9).
#include <type_traits>
#include <variant>

#include "dem/model_impl.hpp"

namespace ryudo::dem {

namespace {
template <class P>
void set_params_drained(P& p, bool on) {
  if constexpr (std::is_same_v<P, IwanClosedLaw::Params> || std::is_same_v<P, IwanDiscreteLaw::Params>) {
    auto& pp = p.es.pore;
    if (on && pp.law == contact::PoreLaw::sand) {
      pp.law = contact::PoreLaw::dry;
      pp.drained_sand = true;
    } else if (!on && pp.drained_sand) {
      pp.law = contact::PoreLaw::sand;
      pp.drained_sand = false;
    }
  }
}
}  // namespace

void Model::set_drained(bool on) {
  // both the law map (the source of the parameter tables) and the tables in use
  for (auto& [key, lp] : impl_->laws) std::visit([&](auto& p) { set_params_drained(p, on); }, lp);
  if (impl_->default_law) std::visit([&](auto& p) { set_params_drained(p, on); }, *impl_->default_law);
  impl_->for_es_groups([&](auto& g) {
    for (auto& p : g.params) set_params_drained(p, on);
  });
  impl_->forces_valid = false;
}

bool Model::drained() const {
  bool any = false;
  impl_->for_es_groups([&](const auto& g) {
    for (const auto& p : g.params) any = any || p.es.pore.drained_sand;
  });
  return any;
}

}  // namespace ryudo::dem
