#pragma once
// ryudo::dem::Model — the DEM core: discs (structure of arrays), segment walls, contact laws per
// material pair, a cell-grid Verlet list with skin, the central-difference (velocity-Verlet
// kick-drift-kick) integrator with local non-viscous damping, and OpenMP over contacts with a
// deterministic reduction (any thread count gives bit-identical results).
//
// Usage (all SI: m, kg, s, N per metre of thickness):
//   Model m;
//   m.add_disc({x, y, R, rho_d, material, region});     // returns a stable disc id
//   m.add_wall({{x0, y0}, {x1, y1}, material, group});  // returns a wall index
//   m.set_default_law(LinearLaw::Params{kn, kt, mu});   // or set_law(mat_a, mat_b, ...)
//   m.set_gravity({0, -9.81}); m.set_local_damping(0.7);
//   m.step(1000);  or  m.run_until(t_end);
// Disc storage is reordered for locality at each neighbour-list rebuild: index the arrays by
// slot, map slot <-> stable id with id(slot) / slot(id).
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/vec2.hpp"
#include "dem/laws.hpp"

namespace ryudo::dem {

struct StepKernels;
struct StepRunner;

// Disc flags.
inline constexpr std::uint8_t kFixed = 1;       // velocity prescribed: zero, or its follow group's
inline constexpr std::uint8_t kNoRotation = 2;  // omega held at zero
inline constexpr std::uint8_t kSpin = 4;        // with kFixed: omega prescribed (set_disc_spin), kept by the kick

struct Disc {
  double x = 0, y = 0, r = 0;
  double density = 0;  // kg/m^3 (disc density rho_d; m = rho_d pi R^2 per metre)
  int material = 0;
  int region = 0;
  std::uint8_t flags = 0;
  double vx = 0, vy = 0, omega = 0;
  double gravity_scale = 1.0;  // buoyancy: (gamma_t - gamma_w)/gamma_t below the water table
};

struct Wall {
  Vec2 a, b;          // end points (m)
  int material = 0;
  int group = 0;      // walls of one group share a prescribed velocity
};

// One contact as seen from outside (VTU output, measures).
struct ContactRecord {
  int id_i = -1;       // disc id
  int id_j = -1;       // disc id, or -1 - wall index for a disc-wall contact
  double nx = 0, ny = 0;   // unit normal from j to i
  double cx = 0, cy = 0;   // contact point (m)
  double fn = 0;       // normal force on i along n (N/m), > 0 compressive
  double ft = 0;       // tangential force on i along perp(n) (N/m)
  double fb0 = 0;      // normal force stored at the end of settling (the paper's F_b0), 0 if none
  double overlap = 0;  // m
  double mr = 0;       // rolling moment on i (N m/m; -mr on j), 0 without rolling resistance
};

// Effective-stress contacts (iwan_sand/clay/dry) over the model, after store_fb0().
struct EffectiveStressSummary {
  std::size_t contacts = 0;      // effective-stress contacts with a state
  std::size_t discs = 0;         // discs with at least one of them
  double mean_ratio = 0;         // mean over those discs of U/sigma_ini (F_b0-weighted per disc)
  double max_ratio = 0;          // max over those discs
  double max_contact_ratio = 0;  // max u/sigma_ini over the contacts
  unsigned long drops = 0;       // turning-point pairs dropped on stack overflow (closed form), summed
  // the closed form's turning-point stacks (4 points inline in every state, up to 32 with the pooled overflow): the deepest,
  // the mean depth over the contacts with a state, and how many hold more than 4 and more than 8 points
  int max_turning_points = 0;
  double mean_turning_points = 0;
  std::size_t turning_points_over_4 = 0, turning_points_over_8 = 0;
};

// Bonds (parallel-bond-like, in parallel with the contact law of the pair): stiffness per unit
// bond area and strengths. Per bond: Rb = radius_factor * min(R_i, R_j), A = 2 Rb x 1 m,
// I = (2 Rb)^3 / 12 per metre; incrementally dF_n = kn_per_area A du_n (tension too),
// dF_s = -ks_per_area A du_s, dM = -moment_factor kn_per_area I dtheta; breaks for good when
// sigma = -F_n/A + |M| Rb / I >= tensile_Pa (F_n < 0 in tension) or tau = |F_s| / A >= shear_Pa.
// moment_factor = 0: a pinned bond (normal and shear force at the bond, no moment from the relative
// rotation; PFC's contact bond); 1 (default): the parallel bond's k_m = kbar_n I.
struct BondParams {
  double kn_per_area = 0, ks_per_area = 0;  // Pa/m (stiffness per unit bond area)
  double tensile_Pa = std::numeric_limits<double>::infinity(), shear_Pa = std::numeric_limits<double>::infinity();
  double radius_factor = 1.0;
  double moment_factor = 1.0;
};
// kbar (Pa/m) that makes a bond between two discs of radius r_mean as stiff as a contact of
// stiffness k_contact (N/m per metre): kbar = k_contact / A, A = 2 radius_factor r_mean. A bond
// with this kbar in parallel with that contact doubles the pair's stiffness; for other radii the
// bond stiffness kbar A scales with min(R_i, R_j) / r_mean.
inline double bond_stiffness_per_area(double k_contact, double r_mean, double radius_factor = 1.0) {
  return k_contact / (2.0 * radius_factor * r_mean);
}
struct BondRecord {
  int id_i = -1, id_j = -1;   // disc ids
  bool intact = true;
  double fn = 0;              // normal force on i along n (from j to i), compression > 0, tension < 0 (N/m)
  double fs = 0;              // shear force on i along perp(n) (N/m)
  double moment = 0;          // moment on i (N m/m)
  double sigma = 0, tau = 0;  // -fn/A + |M| Rb/I and |fs|/A (Pa)
  double area = 0, rb = 0;    // A (m^2 per metre) and Rb (m)
};

// Energy accounting (J per metre), with Model::set_energy_tracking(true): cumulative dissipation
// since tracking was switched on, and the stored energies now.
struct EnergyTerms {
  double slider = 0;          // dissipated by Coulomb sliders (linear law; static stage not counted for iwan_*)
  double dashpot = 0;         // dissipated by contact viscous dashpots (linear law; incl. the no-tension clip)
  double rolling = 0;         // dissipated by the rolling-resistance cap
  double local_damping = 0;   // removed by local non-viscous damping
  double bond_broken = 0;     // strain energy released by bonds at breakage
  double contact_strain = 0;  // now: normal + tangential springs (linear, hooke_bench; normal only for iwan_*) + rolling springs
  double bond_strain = 0;     // now: intact bonds, F_n^2/2k_n + F_s^2/2k_s + M^2/2k_m
  double kinetic = 0;         // now
};

// Wall-clock seconds per phase of the step, cumulative since the model was made (Model::step_times()).
// Serial path: every phase; parallel path: thread 0's share of each phase, and each thread's waits at
// the step's barriers (wait_by_thread; the single-thread sections count as the other threads' wait).
struct StepTimes {
  double pairs = 0;                    // disc-disc passes, all laws (= sum of pairs_by_law)
  double pairs_by_law[kLawKinds] = {}; // by law group (LawKind order); iwan_*: incl. the Iwan and pore-pressure update and rolling
  double walls = 0;                    // disc-wall passes
  double bonds = 0;                    // bond updates and their scatter
  double rebuild = 0;                  // neighbour-list rebuilds (grid, renumbering, candidates, carry-over)
  double integrate = 0;                // kick-drift, damping and second kick (parallel: and the gather)
  double hooks = 0;                    // pre-force and post-step hooks (base motion, recorders, piles: outside dem)
  double other = 0;                    // the rest: wall motion, checks, reductions
  std::vector<double> wait_by_thread;  // parallel path: seconds each thread waited at barriers
  // parallel path: each thread's own seconds in its share of the phases: kick-drift, the pair, wall
  // and bond passes, the gather of the pass outputs, finalize (damping, second kick). Wall seconds,
  // or the thread's CPU seconds (CLOCK_THREAD_CPUTIME_ID: what it computed, whatever the load) after
  // Model::set_thread_cpu_times(true), which costs a system call per phase and thread.
  // rebuild: the thread's share of the neighbour-list rebuilds (its candidate search and fill, and
  // the one-thread phases when it ran them)
  struct ThreadWork { double kick_drift = 0, passes = 0, gather = 0, finalize = 0, rebuild = 0; };
  std::vector<ThreadWork> work_by_thread;
  bool thread_cpu = false;
  long steps = 0;                      // steps timed
};

class Model {
 public:
  Model();
  ~Model();
  Model(const Model&);
  Model& operator=(const Model&);
  Model(Model&&) noexcept;
  Model& operator=(Model&&) noexcept;

  // ---- building -----------------------------------------------------------------------------
  int add_disc(const Disc& d);                   // throws InputError on R <= 0, density <= 0
  int add_wall(const Wall& w);
  void set_law(int material_a, int material_b, const LawParams& p);  // symmetric
  void set_default_law(const LawParams& p);      // for every pair without its own law
  // Rolling resistance per material pair (symmetric; a wall's material pairs like a disc's):
  // a linear rolling spring with a plastic cap (PFC rrlinear type, Ai et al. 2011 type A), in
  // parallel with the pair's contact law. Relative rotation increment dtheta = (w_i - w_j) dt
  // (w_j = 0 for a wall), M_r <- M_r - k_r dtheta, k_r = k_t Rbar^2 (k_t: the law's tangential
  // stiffness; Rbar = R_i R_j / (R_i + R_j), R_i for a wall), |M_r| <= mu_r Rbar F_n; torque M_r on
  // i, -M_r on j; committed with the contact state and carried across list rebuilds. mu_r >= 0
  // (dimensionless); 0 (the default) leaves the contact exactly as without rolling resistance.
  void set_rolling_friction(int material_a, int material_b, double mu_r);
  void set_default_rolling_friction(double mu_r);  // for every pair without its own value
  // How the rolling spring of an effective-stress contact (iwan_*) follows its pore pressure
  // (docs/dem.md "Rolling resistance and pore pressure"): `total` (the default) caps M_r at
  // mu_r Rbar F^n with the total normal force and k_r = k_t Rbar^2; `effective` uses the effective
  // normal force F_b = r F^n (r = 1 - u/sigma_ini of the contact) for the cap and r k_t Rbar^2 for
  // the stiffness. Other laws carry no pore pressure: both rules are the same for them.
  enum class RollingCapRule : std::uint8_t { total = 0, effective = 1 };
  void set_rolling_cap_rule(RollingCapRule rule);
  RollingCapRule rolling_cap_rule() const;
  // The rolling spring's stiffness of an effective-stress contact (iwan_*) once store_fb0() has
  // ended its static stage (docs/dem.md "Rolling stiffness of the effective-stress contacts";
  // docs/effective-stress.md §10.4): `static_kt` (the default) k_r = k_t Rbar^2 with the law's
  // static k_t; `iwan` k_r = (S kappa G0 / d_c) Rbar^2, the contact's Iwan first-branch shear
  // stiffness (S = F^n/sigma_ini with contact_area = current, F_b0/sigma_ini with initial, 1 m for
  // the paper's clay area; kappa G0 = contact_G_factor x G_Pa; d_c the centre distance, 2R at a
  // wall), times r = 1 - u/sigma_ini under RollingCapRule::effective. Static stage and other laws:
  // k_t Rbar^2 under either. critical_dt() already bounds it (es_stiffness_max()).
  enum class RollingStiffness : std::uint8_t { static_kt = 0, iwan = 1 };
  void set_rolling_stiffness(RollingStiffness rule);
  RollingStiffness rolling_stiffness() const;
  void set_gravity(Vec2 g) { gravity_ = g; }
  Vec2 gravity() const { return gravity_; }
  void set_gravity_scale(int id, double s);
  void set_local_damping(double alpha);          // 0 <= alpha < 1
  double local_damping() const { return alpha_; }
  void set_skin(double skin);                    // Verlet skin (m); default 0.3 R_min
  void set_threads(int n);                       // OpenMP threads for step(); default 1
  int threads() const { return threads_; }
  // Below this many discs step() runs on one thread whatever set_threads() says: the thread team's
  // barriers cost more than the work (a 96-disc pile case: 24.6 s with 2 threads on a loaded
  // 2-core machine, 0.4 s with 1). Both paths compute the same results bit for bit.
  static constexpr std::size_t kDefaultParallelMinDiscs = 2000;
  void set_parallel_min_discs(std::size_t n) { parallel_min_discs_ = n; }
  std::size_t parallel_min_discs() const { return parallel_min_discs_; }
  int threads_used() const { return threads_ > 1 && x_.size() >= parallel_min_discs_ ? threads_ : 1; }
  // How long (s) a thread that arrives early at one of the parallel step's barriers polls the phase before
  // it sleeps on the futex (0, the default: C++20 atomic wait alone, i.e. a spin of a few hundred ns). On
  // free cores a poll of some tens of µs saves each barrier the sleeper's wake-up; where other processes
  // hold the cores it spends the time slice the late thread needs. Changes no result (the same
  // synchronisation, bit for bit): a speed setting only.
  void set_barrier_spin(double seconds);
  double barrier_spin() const { return barrier_spin_s_; }
  // Time step: auto dt = fs sqrt(m_min/k_max) (fs = 0.2 default), or a user dt (InputError if
  // above dt_crit). Evaluated when the first step runs (or on dt()), printed with dt/dt_crit.
  void set_dt_factor(double fs);
  void set_dt(double dt);
  double dt();
  // sqrt(m_min / k_max) over free discs: k_max = every law's max(K_n, K_t) in use, plus the stiffest
  // intact bond, and after store_fb0() the effective-stress contacts' Iwan shear stiffness
  // (es_stiffness_max()). store_fb0() makes dt be derived again.
  double critical_dt() const;
  // max over touching effective-stress contacts of S r_max G0 / d_c (N/m per metre): the first-branch
  // (steepest) tangent of the Iwan shear, S = max(F^n, F_b0)/sigma_ini (1 m for clay_area = paper),
  // G0 = contact_G_factor x G_Pa, r_max = 2 with negative_u (r = 1 - u/sigma_ini), else 1;
  // d_c = centre distance (2R at a wall). 0 before store_fb0().
  double es_stiffness_max() const;
  void set_quiet(bool q) { quiet_ = q; }        // no dt line in the log (internal models)
  void set_overlap_limit(double fraction);       // overlap > fraction * R_min of the pair: unstable (default 0.5)
  void set_disc_radius(int id, double r, bool keep_density = true);
  void set_disc_density(int id, double rho);
  void set_disc_flags(int id, std::uint8_t flags);
  void set_disc_material(int id, int material);  // the pair laws and rolling friction follow at once
  void set_disc_velocity(int id, Vec2 v, double omega = 0);
  void set_disc_position(int id, Vec2 p);
  // Prescribed-velocity discs following a wall group (a rough base): flags kFixed, velocity =
  // the group's velocity every step. group = -1: held still.
  void set_disc_follow_group(int id, int group);
  // A fixed disc that turns: angular velocity omega (rad/s, counter-clockwise) from the next drift on,
  // kept by the kick until set again (flag kSpin); the contact and bond kinematics see it. Used by the
  // pile proxies (coupling/piles.cpp) to turn with the beam. Cheap: no force re-evaluation.
  void set_disc_spin(int id, double omega);
  // Flags every disc whose lowest point lies within `thickness` above min_y of group `group`'s
  // walls to follow that group (the lowest layer fixed to the base). Returns how many.
  int fix_lowest_layer(int group, double thickness);
  void remove_discs(const std::vector<int>& ids);  // renumbers nothing: ids of the rest stay; their bonds go
  // Bonds every disc-disc pair whose gap (centre distance - R_i - R_j) <= gap_m and for which
  // which(id_i, id_j) is true (id_i < id_j); pairs already bonded (intact or broken) are skipped.
  // The bond starts unloaded in the current configuration. Returns the number of new bonds.
  int bond_pairs(const std::function<bool(int, int)>& which, const BondParams& p, double gap_m = 0.0);

  // Periodic boundary in x (the shear direction of a simple-shear cell), off by default: discs
  // leaving at x1 re-enter at x0 (positions are wrapped into [x0, x1) at every neighbour-list
  // rebuild; between rebuilds a disc may lie up to half a skin outside), contacts across the seam
  // use the image shift +-L (L = x1 - x0; a pair's shift is fixed at the list build), the cell grid
  // wraps in x. L must hold at least 3 grid cells (3 (2 R_max + skin)): else InputError at the next
  // step. Walls are not periodic: one that crosses the seam (a platen) must extend at least
  // R_max + skin beyond x0 and x1. An intact bond across the seam uses the nearest image
  // (bond_pairs itself does not look across the seam). set_periodic_x(0, 0): off again.
  void set_periodic_x(double x0, double x1);
  bool periodic_x() const;
  double periodic_length() const;  // L, 0 when off
  double periodic_x0() const;
  // dx reduced to its nearest periodic image (dx itself when off): branch vectors from a disc to a
  // contact point across the seam (ContactRecord::cx lies beside disc i).
  double min_image_dx(double dx) const;

  // ---- walls in motion ----------------------------------------------------------------------
  void set_wall_group_velocity(int group, Vec2 v);
  Vec2 wall_group_velocity(int group) const;
  Vec2 wall_group_displacement(int group) const;  // since construction
  // Called every step after the drift and before forces, at the new time(); may set gravity, wall
  // velocities (used for this step's contact forces and the next drift) or anything cheap.
  void set_pre_force_hook(std::function<void(Model&)> f) { pre_force_ = std::move(f); }
  // Called after every completed step.
  void set_post_step_hook(std::function<void(Model&)> f) { post_step_ = std::move(f); }

  // ---- running ------------------------------------------------------------------------------
  void step(long n = 1);
  // Steps until time() >= t_end (to within dt/2); the callback (if any) runs after each step and
  // may return false to stop early. Returns steps taken.
  long run_until(double t_end, const std::function<bool(Model&)>& per_step = {});
  double time() const { return time_; }
  void set_time(double t) { time_ = t; }
  long steps_done() const { return steps_; }
  long rebuilds() const { return rebuilds_; }
  // The parallel step's split of the current lists (threads 0: none yet): discs whose contributions
  // all come from their own thread's blocks (added as the passes go) and the others (gathered).
  struct ParallelSplit { int threads = 0; std::size_t interior = 0, boundary = 0; };
  ParallelSplit parallel_split() const;
  // Off: the parallel step gathers every disc's contributions after the passes, as before the split
  // (for measuring it; results are identical either way). On by default.
  void set_parallel_split(bool on);
  void store_fb0();                              // F_b0 := current normal force of each contact
  void clear_contact_state();                    // forget all contact histories (and F_b0)
  // Drained effective-stress contacts: while on, iwan_sand contacts use the dry law (u = 0, F^s =
  // A_c T) and keep no pore pressure; off restores them. Used to bring the assembly to equilibrium
  // under the Iwan shear before shaking (dem/model_es.cpp, docs/effective-stress.md §9).
  void set_drained(bool on);
  bool drained() const;
  // For the effective-stress laws store_fb0() also ends the static stage: each touching contact
  // gets EffectiveStressShear::initial(F_b0 = F^n, static shear, sigma_ini); contacts formed
  // later get formed(F^n, mean u/sigma_ini of the two discs at the last list build).

  // ---- reading ------------------------------------------------------------------------------
  std::size_t size() const { return x_.size(); }
  std::size_t wall_count() const { return walls_.size(); }
  const Wall& wall(int k) const { return walls_[k]; }
  int id(std::size_t slot) const { return id_[slot]; }
  std::size_t slot(int id) const { return slot_of_id_[id]; }
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  const std::vector<double>& vx() const { return vx_; }
  const std::vector<double>& vy() const { return vy_; }
  const std::vector<double>& omega() const { return w_; }
  const std::vector<double>& radius() const { return r_; }
  const std::vector<double>& mass() const { return m_; }
  const std::vector<int>& material() const { return mat_; }
  const std::vector<int>& region() const { return region_; }
  const std::vector<std::uint8_t>& flags() const { return flags_; }
  const std::vector<double>& gravity_scale() const { return gscale_; }
  // Total force on each disc at the last force evaluation, before local damping (N/m).
  const std::vector<double>& unbalanced_fx() const { return ux_; }
  const std::vector<double>& unbalanced_fy() const { return uy_; }
  const std::vector<double>& unbalanced_torque() const { return uq_; }  // N m/m, before local damping
  Disc disc(int id) const;                       // by stable id

  // Per disc (indexed by stable id): U/sigma_ini, the F_b0-weighted mean of u/sigma_ini over the
  // disc's effective-stress contacts (theory.md §2.5); 0 for discs without such contacts.
  std::vector<double> u_ratio_by_id() const;
  EffectiveStressSummary effective_stress_summary() const;
  // Every touching contact (disc-disc, disc-wall) with the forces of the current state. A read: the
  // model is left as it was (forces out of date are evaluated on a copy; update_forces() is the call
  // that brings this model's own forces and unbalanced_* arrays up to date).
  std::vector<ContactRecord> contacts() const;
  // The heap bytes the model's arrays hold (each vector's capacity times its record size), by part: what a run's
  // memory per disc is made of (#19 item 3; docs/dem.md "Session 16"). states / carried: the contact-law states of the
  // candidate lists (pairs and walls) and the copies carried across a rebuild (with their keys, F_b0 and M_r; filled only
  // during a rebuild since DEM state version 3, so between rebuilds this is their capacity). overflow: the closed form's
  // pooled turning-point blocks (docs/dem.md "Session 17").
  struct MemoryUse {
    std::size_t discs = 0;      // the disc arrays (slot order) and their packed copies
    std::size_t lists = 0;      // the candidate lists without their states: ids, coefficients, forces, rolling, shifts
    std::size_t states = 0;     // the candidates' contact states
    std::size_t carried = 0;    // the carried states
    std::size_t search = 0;     // grid, Morton order, gather CSR and output slots, the parallel split, rebuild scratch
    std::size_t bonds = 0;
    std::size_t other = 0;      // law tables, energy partial sums, per-id ratios, walls
    std::size_t overflow = 0;   // the closed form's pooled turning-point blocks (every chunk) and free lists
    std::size_t overflow_blocks = 0;  // blocks allocated (in chunks)
    std::size_t overflow_held = 0;    // blocks a list's state holds
    std::size_t overflow_put_reallocations = 0;  // give-backs that had to enlarge a free list (an allocation in the pass; 0)
    std::size_t overflow_moved = 0;   // held blocks the rebuilds' sweeps have moved to free a chunk (so far)
    std::size_t candidates = 0;      // pair and wall candidates (list entries)
    std::size_t carried_count = 0;   // carried states
    std::size_t total() const { return discs + lists + states + carried + search + bonds + other + overflow; }
  };
  MemoryUse memory_use() const;
  std::size_t bond_count(bool intact_only = true) const;
  std::size_t bonds_broken() const;
  std::vector<BondRecord> bonds() const;         // every bond, in creation order (forces as committed)
  std::size_t contact_count(bool include_walls = false) const;
  double kinetic_energy() const;                 // translational + rotational (J/m)
  double translational_kinetic_energy() const;
  double boundary_work() const { return boundary_work_; }  // work of moving walls on discs (J/m)
  // mean |unbalanced force| over free discs / mean |contact force| over contacts
  double unbalanced_ratio() const;
  const StepTimes& step_times() const { return times_; }
  void set_thread_cpu_times(bool on) { times_.thread_cpu = on; }  // StepTimes::work_by_thread in CPU seconds
  // Energy accounting: when on, each step adds the slider, dashpot, rolling-cap and local-damping
  // dissipation (deterministic: the same for any thread count); off by default (no cost).
  void set_energy_tracking(bool on);
  EnergyTerms energy() const;
  // Forces consistent with the current positions (evaluates them if the model changed).
  void update_forces();

  // ---- state (checkpoints; dem/model_state.cpp) ---------------------------------------------
  // Everything that decides the future trajectory as bytes: N steps straight equal N/2 steps,
  // write_state, read_state into a fresh Model, N/2 steps, bit for bit. read_state replaces this
  // model's state but keeps its thread count (set it before reading: set_threads forces a list
  // rebuild), quiet flag and hooks; on corrupt or incompatible data it throws InputError naming
  // `context` and leaves the model unchanged.
  std::string write_state() const;
  void read_state(const std::string& bytes, const std::string& context);
  // The contact-law table's signature (kinds and record sizes) a state is tied to.
  static std::string state_signature();

 private:
  struct Impl;
  friend struct Impl;
  friend struct StepKernels;
  friend struct StepRunner;
  std::unique_ptr<Impl> impl_;

  // disc arrays (slot order)
  std::vector<double> x_, y_, vx_, vy_, w_, r_, m_, invm_, invI_, fx_, fy_, tq_, ux_, uy_, gscale_, x0_, y0_, uq_;
  std::vector<int> mat_, region_, id_, follow_;
  std::vector<std::uint8_t> flags_;
  std::vector<std::size_t> slot_of_id_;
  std::vector<Wall> walls_;
  std::vector<Vec2> wall_v_, wall_disp_;  // per group
  Vec2 gravity_{0, 0};
  double alpha_ = 0, skin_ = -1, dt_ = 0, user_dt_ = 0, fs_ = 0.2, overlap_limit_ = 0.5;
  double time_ = 0, boundary_work_ = 0;
  long steps_ = 0, rebuilds_ = 0;
  int threads_ = 1;
  std::size_t parallel_min_discs_ = kDefaultParallelMinDiscs;
  double barrier_spin_s_ = 0;
  bool quiet_ = false;
  std::function<void(Model&)> pre_force_, post_step_;
  StepTimes times_;
};

}  // namespace ryudo::dem
