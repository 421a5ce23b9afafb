#pragma once
// A run plan: the case file resolved against its geometry before any disc exists. Everything that
// can be checked before the run is checked here (exit 2), so `ryudo info` and `ryudo run` refuse
// the same inputs with the same messages.
#include <optional>
#include <string>
#include <vector>

#include "coupling/base_motion.hpp"
#include "coupling/pile_spec.hpp"
#include "io/case.hpp"
#include "io/geometry.hpp"
#include "io/ground.hpp"
#include "io/spec_material.hpp"
#include "io/spec_run.hpp"

namespace ryudo::coupling {

struct MaterialPlan {
  io::MaterialSpec spec;  // the material as the case gives it (io/spec_material)
  std::string name, group, law;
  const io::Region* region = nullptr;
  double unit_weight = 0, density_bulk = 0;  // γ_t (N/m³), ρ_t (kg/m³)
  double radius = 0, r_lo = 0.833, r_hi = 1.167, porosity = 0.16;
  double kn = 0, ks = 0, friction_rad = 0, damping_ratio = 0;
  double rolling_friction = 0;  // μ_r (materials.*.rolling_friction)
  long priority = 0;
  double est_discs = 0;     // area (1 − n) / (π E[R²])
  double m_min = 0;         // lightest disc (kg per m), ρ_d π R_min²
  // law = iwan_*: the Iwan shear's first-branch stiffness S κ G / d_c of a contact carrying F^n = σ_ini d_c,
  // i.e. κ G (N/m); with clay_area = "paper" (S = 1 m) κ G / d_c at the smallest d_c = 2 r_lo R̄. 0 otherwise.
  double k_es_ref = 0;
};

// The files a run reads besides its case (the geometry, a file motion) as the run first read them,
// with a digest of each file's bytes. Checkpoints carry them: a resume uses these and opens no file
// (the case, its geometry and its motion may since have been edited, moved or deleted); a branch
// takes the settled run's geometry and refuses a geometry file changed since.
struct RunInputs {
  std::optional<io::Geometry> geometry;  // geometry.kind = "file"
  std::string geometry_digest;
  std::optional<BaseMotion> motion;      // motion.kind = "file": the processed record
  std::string motion_digest;
  struct File {
    std::string path, text;
  };
  std::optional<File> ground;            // ground.file: the calibration file's path and bytes
};

// What the materials stand on: the case's ground-calibration file (ground.file) and, per material
// (Plan::materials' order), whether it runs on a calibration for its radius.
struct GroundPlan {
  std::optional<io::GroundFile> file;
  std::vector<io::MaterialGround> materials;
  int uncalibrated() const;
};

struct Plan {
  const io::CaseFile* cs = nullptr;
  io::RunSpecs specs;  // [run], [walls], [stages.*], [outputs] typed (io/spec_run.hpp)
  io::Geometry geometry;
  std::vector<MaterialPlan> materials;
  GroundPlan ground;
  std::vector<PileSpec> piles;  // [piles.*], read once (read_piles) and checked against the geometry
  std::vector<Vec2> water_table;  // empty: dry
  double gravity = 9.81;
  double est_discs = 0;
  double kmax = 0, m_min = 0, dt_crit = 0, dt = 0, dt_safety = 0.2;
  // The effective-stress stages' time step, estimated: once settled, Model::critical_dt() adds every
  // touching contact's Iwan stiffness S κ G / d_c (S = F^n/σ_ini), which on calibrated ground (κ > 1)
  // can exceed K_n; the estimate takes kForceChainFactor × the largest k_es_ref. = dt when no material
  // is an iwan_* law, or the Iwan term stays below k_max, or run.dt_s is given (the run refuses it then
  // if it is above the shaking dt_crit).
  double dt_shake = 0, k_es_est = 0;
  double shake_duration = 0, settle_t_max = 0;
  double est_contacts = 0, est_memory_bytes = 0;
  std::string motion_description;  // a file motion, read and processed while planning
  RunInputs inputs;                // what was read from files (or taken from a checkpoint)
  std::string summary() const;  // human-readable, for `ryudo info`
  std::string ground_summary() const;  // the ground lines of summary(): every uncalibrated material named
  // Water-table elevation at x (−inf when dry).
  double water_at(double x) const;
};

// `carried`: inputs from a checkpoint, used instead of reading the files (each one that is set).
Plan make_plan(const io::CaseFile& cs, const RunInputs* carried = nullptr);

}  // namespace ryudo::coupling
