// Bit-for-bit fingerprint of the DEM core: small packed assemblies run with every contact law
// (linear, hooke_bench, iwan closed and discrete with store_fb0 and shaking), rolling resistance,
// bonds, local damping, energy tracking and moving walls, on 1 and 2 threads. Prints one FNV-1a
// hash of the disc state (x, y, vx, vy, omega by stable id) and of the energy terms per scenario
// and thread count: run it before and after a change to the step and diff the output (any
// change in the physics shows as a different hash).
//   bench_dem_fingerprint [steps=600]
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>

#include "dem/model.hpp"
#include "dem/pack.hpp"
#include "dem/state_hash.hpp"

using namespace ryudo;
using namespace ryudo::dem;

namespace {

std::uint64_t energy_hash(const Model& m) {
  const EnergyTerms e = m.energy();
  Fnv1a H;
  H.add(e.slider); H.add(e.dashpot); H.add(e.rolling); H.add(e.local_damping); H.add(e.bond_broken);
  H.add(e.contact_strain); H.add(e.bond_strain); H.add(e.kinetic); H.add(m.boundary_work());
  return H.h;
}

Model base_model(int seed) {
  Model m;
  m.set_quiet(true);
  PackRegion a;
  a.id = 1; a.material = 0; a.rho_t = 1900; a.r_mean = 0.15; a.porosity = 0.18;
  a.polygon = {{0, 0}, {10, 0}, {10, 2}, {0, 2}};
  PackRegion b = a;
  b.id = 2; b.material = 1;
  b.polygon = {{0, 2}, {10, 2}, {10, 4}, {0, 4}};
  PackParams pp;
  pp.seed = seed;
  pp.kn = 5e7;
  pp.max_rescales = 2;
  pack_regions(m, {a, b}, pp);
  m.add_wall({{-1, 0}, {11, 0}, 2, 0});
  m.add_wall({{0, -1}, {0, 8}, 2, 0});
  m.add_wall({{10, -1}, {10, 8}, 2, 0});
  return m;
}

void shake_hook(Model& m) {
  const double t0 = m.time();
  m.set_pre_force_hook([t0](Model& mm) {
    const double t = mm.time() - t0, v = 0.4 * std::sin(2 * M_PI * 2.0 * t);
    mm.set_wall_group_velocity(0, {v, 0});
  });
}

void report(const char* name, const Model& base, long steps, bool energy, void (*prep)(Model&)) {
  for (int threads : {1, 2}) {
    Model m = base;
    m.set_threads(threads);
    m.set_parallel_min_discs(0);  // the parallel path at any size (what is compared)
    m.set_energy_tracking(energy);
    if (prep) prep(m);
    m.step(steps);
    std::printf("%-22s threads %d  state %016llx  energy %016llx  rebuilds %ld contacts %zu\n", name, threads,
                static_cast<unsigned long long>(state_hash(m)), static_cast<unsigned long long>(energy_hash(m)),
                m.rebuilds(), m.contact_count(true));
  }
}

}  // namespace

int main(int argc, char** argv) {
  const long steps = argc > 1 ? std::atol(argv[1]) : 600;
  const Model packed = base_model(3);

  // 1. linear and hooke_bench mixed, settling with local damping, then shaking walls
  {
    Model m = packed;
    m.set_law(0, 0, LinearLaw::Params{5e7, 5e7, 0.5, 0.1, 0.1});
    m.set_law(1, 1, HookeBenchLaw::Params{5e7, 5e7, 0.5, 100.0, 50.0});
    m.set_law(0, 1, LinearLaw::Params{5e7, 5e7, 0.4, 0.1, 0.0});
    m.set_default_law(HookeBenchLaw::Params{5e7, 5e7, 0.5, 100.0, 50.0});
    m.set_gravity({0, -9.81});
    m.set_local_damping(0.7);
    report("linear+hooke settle", m, steps, true, nullptr);
    m.step(steps);
    m.set_local_damping(0.0);
    m.fix_lowest_layer(0, 0.05);
    report("linear+hooke shake", m, steps, true, shake_hook);
    // with rolling resistance
    m.set_default_rolling_friction(0.1);
    m.set_rolling_friction(0, 0, 0.2);
    report("linear+hooke rolling", m, steps, true, shake_hook);
    // bonds between material-0 discs
    Model b = m;
    BondParams bp;
    bp.kn_per_area = bond_stiffness_per_area(5e7, 0.15);
    bp.ks_per_area = bp.kn_per_area;
    bp.tensile_Pa = 2e5;
    bp.shear_Pa = 2e5;
    b.bond_pairs([&](int, int) { return true; }, bp, 1e-3);
    report("bonds", b, steps, true, shake_hook);
  }
  // 2. effective-stress laws: static stage, store_fb0, shaking; shear_update named (the incremental lines are those of
  // the scenarios before the form was named, whatever the default; slip_area: the drift-free form)
  // (slip_area_cap: slip_area with tan φ_max 0.15 instead of τ_max/σ_ini = 0.7, so that the shear cap binds)
  for (const char* form_tag : {"incremental", "slip_area", "slip_area_cap"})
  for (const char* kind : {"closed", "discrete"}) {
    const bool cap = std::string(form_tag) == "slip_area_cap";
    const char* form = cap ? "slip_area" : form_tag;
    const std::map<std::string, double> v = {{"kn_N_per_m", 5e7}, {"friction_deg", 35.0}, {"G_Pa", 2e7},
                                             {"K_Pa", 1e8}, {"tau_max_Pa", 14e3}, {"sigma_ini_Pa", 20e3},
                                             {"alpha", 0.5}, {"beta", 1.0}, {"iwan_elements", 20}};
    std::map<std::string, double> vv = v;
    if (std::string(kind) == "closed") vv.erase("iwan_elements");
    if (cap) vv["tan_phi_max"] = 0.15;
    Model m = packed;
    m.set_law(0, 0, make_law("iwan_sand", vv, {{"iwan", kind}, {"shear_update", form}}));
    m.set_law(1, 1, make_law("iwan_dry", vv, {{"iwan", kind}, {"shear_update", form}}));
    m.set_law(0, 1, LinearLaw::Params{5e7, 5e7, 0.5, 0.05, 0.0});
    m.set_default_law(LinearLaw::Params{5e7, 5e7, 0.5, 0.05, 0.0});
    m.set_default_rolling_friction(0.1);
    m.set_gravity({0, -9.81});
    m.set_local_damping(0.7);
    m.step(2 * steps);
    m.set_local_damping(0.0);
    m.store_fb0();
    const bool inc = std::string(form) == "incremental";
    const std::string tag = inc ? "" : cap ? " cap" : " slip";
    const std::string name = std::string("iwan ") + kind + (inc ? " shake" : cap ? " slip cap" : " slip_area");
    report(name.c_str(), m, steps, true, shake_hook);
    if (std::string(kind) == "closed") {  // the rolling rules of the effective-stress contacts
      Model e = m;
      e.set_rolling_cap_rule(Model::RollingCapRule::effective);
      report(("iwan closed roll-eff" + tag).c_str(), e, steps, true, shake_hook);
      e.set_rolling_stiffness(Model::RollingStiffness::iwan);
      report(("iwan closed roll-iwan" + tag).c_str(), e, steps, true, shake_hook);
    }
  }
  return 0;
}
