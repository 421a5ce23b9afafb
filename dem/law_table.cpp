// The material-pair law table: each law in use gets a row in its group's parameter table, each
// material pair a reference (kind, row), its rolling friction and the tangential stiffness of its
// law (for the rolling spring).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/timer.hpp"
#include "dem/model.hpp"
#include "dem/model_impl.hpp"
#include "dem/step_kernels.hpp"

namespace ryudo::dem {

void StepKernels::build_law_table() {
  auto& im = I;
  int nmat = 0;
  for (int m : M.mat_) nmat = std::max(nmat, m + 1);
  for (const auto& w : M.walls_) nmat = std::max(nmat, w.material + 1);
  for (const auto& [k, p] : im.laws) nmat = std::max(nmat, k.second + 1);
  for (const auto& [k, v] : im.rolling) nmat = std::max(nmat, k.second + 1);
  im.nmat = nmat;
  im.table.assign(static_cast<std::size_t>(nmat) * nmat, LawRef{});
  im.for_groups([](auto& g) { g.params.clear(); });
  auto add = [&](const LawParams& lp) {
    LawRef ref;
    ref.kind = static_cast<int>(lp.index());
    std::visit(
        [&](const auto& p) {
          using P = std::decay_t<decltype(p)>;
          im.for_groups([&](auto& g) {
            if constexpr (std::is_same_v<typename std::decay_t<decltype(g)>::Params, P>) {
              ref.index = static_cast<int>(g.params.size());
              g.params.push_back(p);
            }
          });
        },
        lp);
    return ref;
  };
  std::optional<LawRef> dflt;
  if (im.default_law) dflt = add(*im.default_law);
  im.roll_table.assign(static_cast<std::size_t>(nmat) * nmat, 0.0);
  im.kt_table.assign(static_cast<std::size_t>(nmat) * nmat, 0.0);
  auto kt_of = [](const LawParams& lp) { return std::visit([](const auto& q) { return q.kt; }, lp); };
  for (int a = 0; a < nmat; ++a)
    for (int b = a; b < nmat; ++b) {
      auto it = im.laws.find({a, b});
      LawRef ref;
      double kt = 0;
      if (it != im.laws.end()) { ref = add(it->second); kt = kt_of(it->second); }
      else if (dflt) { ref = *dflt; kt = kt_of(*im.default_law); }
      im.table[static_cast<std::size_t>(a) * nmat + b] = ref;
      im.table[static_cast<std::size_t>(b) * nmat + a] = ref;
      auto rt = im.rolling.find({a, b});
      const double mu_r = rt != im.rolling.end() ? rt->second : im.default_rolling;
      im.roll_table[static_cast<std::size_t>(a) * nmat + b] = im.roll_table[static_cast<std::size_t>(b) * nmat + a] = mu_r;
      im.kt_table[static_cast<std::size_t>(a) * nmat + b] = im.kt_table[static_cast<std::size_t>(b) * nmat + a] = kt;
    }
  im.laws_dirty = false;
}

LawRef StepKernels::law(int a, int b) const {
  LawRef ref = I.law_for(a, b);
  if (ref.kind < 0)
    throw InputError("", "contact law", fmt::format("material pair ({}, {}) has no contact law", a, b),
                     "set_law(a, b, ...) or set_default_law(...)");
  return ref;
}

}  // namespace ryudo::dem
