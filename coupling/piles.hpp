#pragma once
// Piles in the DEM soil: Euler–Bernoulli beams carrying proxy discs (theory §5.3–5.4, docs/piles.md).
//
// A pile is a beam (beam::Beam) on the axis polyline. A row of proxy discs sits on the axis; each
// is a fixed disc whose velocity follows the beam (its own follow group, so the core's kick keeps
// it) and which turns with the beam's rotation at its arc position (dem::Model::set_disc_spin); its
// unbalanced force and its torque about its centre (soil contacts and bonds only, no weight) become a
// consistent point load and point moment on the beam. Glued discs (PileModel::glue, no case uses it
// now) follow the axis point in translation only and pass their force only.
// The beam is advanced by implicit Newmark (factored once) with the DEM time step, lumped and
// mass-scaled (quasi-static use), with mass-proportional damping; every work term is tracked.
#include <memory>
#include <string>
#include <vector>

#include "beam/beam.hpp"
#include "beam/section.hpp"
#include "beam/steel.hpp"
#include "coupling/extension.hpp"
#include "coupling/pile_spec.hpp"
#include "io/spec_pile.hpp"
#include "dem/model.hpp"
#include "dem/pack.hpp"

namespace ryudo::io {
class ByteWriter;
class ByteReader;
class CaseFile;
}  // namespace ryudo::io

namespace ryudo::coupling {


// One attached disc (a proxy or a glued soil disc).
struct Attached {
  int id = -1, group = -1;
  double s = 0;       // arc position of its projection on the axis
  Vec2 offset{};      // centre − axis point, in the installed configuration
  Vec2 x0{};          // installed centre
  bool proxy = true;
  double mass = 0;    // kg/m (glued discs: carried by the beam's mass)
};

struct PileEnergy {
  double head_work = 0;       // ∫ F_head · du_head
  double soil_work_on_beam = 0;  // ∫ f_soil · du (negative: the pile pushes the soil)
  double beam_damping = 0;    // ∫ vᵀ C v dt
  double strain = 0, kinetic = 0;  // beam, current
  double beam_residual() const { return head_work + soil_work_on_beam - strain - kinetic - beam_damping; }
};

class PileModel {
 public:
  explicit PileModel(PileSpec spec);
  const PileSpec& spec() const { return spec_; }
  beam::Beam& beam() { return *beam_; }
  const beam::Beam& beam() const { return *beam_; }

  // Adds the proxy discs (material `proxy_material`, density rho) with follow groups from
  // `first_group`; returns the next free group. Soil discs overlapping a proxy are absorbed
  // (shrunk to a point inside the proxy, following it: the core cannot remove discs mid-run
  // without renumbering the pipeline's id-indexed arrays).
  // With install = "packed" the proxies are the fixed discs prepare_packing placed (material
  // `proxy_material` at the proxy points); none is absorbed.
  int install(dem::Model& m, int proxy_material, double rho, int first_group);
  // The proxies' arc positions and centres on the axis (spacing L/⌊L/2R⌋ ≥ 2R), head first.
  std::vector<std::pair<double, Vec2>> proxy_points() const;
  // Glue disc `id` to the beam's cross-section (rigid follow); returns false if already attached.
  bool glue(dem::Model& m, int id, int group);
  const std::vector<Attached>& attached() const { return att_; }
  std::vector<int> proxy_ids() const;
  std::vector<int> absorbed_ids() const { return absorbed_; }
  void absorb(dem::Model& m, int id);

  // Builds the Newmark integrator for the DEM step dt. a_M: mass-proportional damping (1/s).
  void start(double dt, double rhoA_min, double a_M, double a_K = 0);
  // After each DEM step: soil forces → loads, one Newmark step, attached velocities for the next drift.
  void post_step(dem::Model& m, double head_load);
  // |f − K u| over the free DOFs / |F_head| (0 load: / 1 N): the beam's static equilibrium residual.
  double equilibrium_residual() const;

  const beam::Vec& u() const { return u_; }
  const beam::Vec& soil_loads() const { return f_soil_; }
  const PileEnergy& energy() const { return en_; }
  double ground_arc() const { return s_ground_; }  // arc length of the ground surface crossing
  void set_ground_arc(double s) { s_ground_ = s; }
  double head_dx() const { return u_[beam::Beam::dof(0, beam::Dof::X)]; }
  // Soil reaction per unit length at node k along the local normal (N/m per m), resisting +w: p = −f·n / trib.
  std::vector<double> soil_reaction() const;
  // Soil moment per unit length at node k (N m/m per m, counter-clockwise): the proxies' torque about
  // their centres as nodal moment loads / trib — the part of the soil's action a Winkler bed has not.
  std::vector<double> soil_moment() const;
  // The bonds' share of soil_moment (issue 6, docs/piles.md): per node and unit length (N m/m per m,
  // counter-clockwise), over the intact bonds with one end on a proxy: `rot` the bond moments (k̄_n I Δθ,
  // zero for pinned pile bonds), `shear` the bond shear forces × their arm about the proxy centre. The
  // rest of soil_moment is the contacts' (shear × arm, rolling). Set-up/output code: allocates.
  struct BondMoments {
    std::vector<double> rot, shear;
  };
  BondMoments bond_moments(const dem::Model& m) const;
  std::vector<double> node_deflection() const;  // w at nodes (along the local normal)
  double dt() const { return dt_; }

  // Checkpoints (coupling/piles_state.cpp): everything post_step and the outputs read; read_state
  // into a model built from the same spec rebuilds the Newmark integrator (start) bit for bit.
  void write_state(io::ByteWriter& w) const;
  void read_state(io::ByteReader& r);

 private:
  PileSpec spec_;
  std::unique_ptr<beam::Beam> beam_;
  std::unique_ptr<beam::Newmark> nm_;
  beam::SpMat K_, C_;
  std::vector<Attached> att_;
  std::vector<int> absorbed_;
  beam::Vec u_, f_soil_, f_head_, f_prev_;
  PileEnergy en_;
  double dt_ = 0, a_M_ = 0, a_K_ = 0, s_ground_ = 0, strain0_ = 0;
  double rhoA0_ = 0, rhoA_min_ = 0;
  Vec2 target(const Attached& a, const beam::Vec& u) const;
};

// Piles of a case (nullptr when the case has no [piles.*] table). Input errors (a polyline
// outside the soil, R ≤ 0, a modifier naming a missing pile or region) throw InputError (exit 2).
std::unique_ptr<RunExtension> make_piles(const Plan& plan);

// The cross-section of a pile (piles.<name>.*, as io::read_pile_keys gives them) per metre of wall, through beam/section: a steel
// pipe from D_m, t_m and spacing_m (beam::pipe_section, beam::per_metre), each of I_m4_per_m,
// A_m2_per_m, Z_m3_per_m given replacing the pipe's value. Refused (exit 2, naming the key) without a
// second moment of area. Used by the run and by `ryudo pile-check --case`.
// Errors name the case's key (cs.fail).
beam::Section pile_section(const io::CaseFile& cs, const io::PileKeys& pile);
// The steel grade of the pile (piles.<name>.grade).
beam::Grade pile_grade(const io::CaseFile& cs, const io::PileKeys& pile);
// The section the steel check uses: `s` itself, or with A = ∞ when no area is given (σ = |M|/Z).
beam::Section check_section(const beam::Section& s);

// Piles with install = "packed": their proxies as fixed discs for the packing (dem::PackParams::fixed,
// material nmat + 2, follow groups from 16 as PileModel::install gives them) and the proxy–soil laws set
// in `m`, so the soil is packed and settled around them; PileModel::install takes those discs as its
// proxies. No pile of that kind: nothing changes. Called by coupling/stages.cpp pack_stage.
void prepare_packing(dem::Model& m, const Plan& plan, dem::PackParams& pp);

}  // namespace ryudo::coupling
