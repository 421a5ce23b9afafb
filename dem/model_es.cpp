// Model operations on the effective-stress contact laws that are not part of the step: the end of
// the static stage (store_fb0) and the drained switch used by the Iwan equilibrium stage
// (docs/effective-stress.md §9).
#include <type_traits>
#include <variant>

#include "dem/model_impl.hpp"
#include "dem/step_kernels.hpp"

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

void Model::store_fb0() {
  update_forces();
  impl_->for_groups([](auto& g) {
    for (std::size_t p = 0; p < g.pi.size(); ++p) g.fb0[p] = g.fn[p];
    for (std::size_t p = 0; p < g.wi.size(); ++p) g.wfb0[p] = g.wfn[p];
  });
  // effective-stress contacts: initial(...) from F_b0 = F^n and the static shear (the force on
  // disc i is -F^s t, so F^s_0 = -ft); every contact of these groups leaves the static stage
  impl_->for_es_groups([](auto& g) {
    using Law = typename std::decay_t<decltype(g)>::LawT;
    auto init = [&](auto& st, auto& c, double fn, double ft) {
      c.shaking = 1;
      const auto& P = g.params[c.law];
      if (fn > 0) {
        st.es = Law::Shear::initial(P.es, fn, -ft, P.es.pore.sigma_ini);
        st.mode = 1;
      } else {
        st = typename Law::State{};
      }
    };
    for (std::size_t p = 0; p < g.pi.size(); ++p) init(g.st[p], g.coef[p], g.fn[p], g.ft[p]);
    for (std::size_t p = 0; p < g.wi.size(); ++p) init(g.wst[p], g.wcoef[p], g.wfn[p], g.wft[p]);
  });
  impl_->shaking = true;
  impl_->disc_ru.assign(slot_of_id_.size(), 0.0);
  impl_->forces_valid = false;
  impl_->dt_ready = false;  // the Iwan shear stiffness now enters dt_crit
}

}  // namespace ryudo::dem
