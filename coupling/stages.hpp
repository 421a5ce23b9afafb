#pragma once
// The stages of a run, each a function of the model and the plan: build, pack, settle, shake.
#include <optional>
#include <vector>

#include "coupling/base_motion.hpp"
#include "coupling/plan.hpp"
#include "dem/model.hpp"
#include "dem/settle.hpp"

namespace ryudo::coupling {

struct Built {
  dem::Model model;
  int wall_material = 0, base_material = 0;   // material ids of the side walls and the base
  int base_group = 0;                          // wall group of the base
  std::vector<int> moving_groups;              // wall groups that follow the base motion
  double r_max = 0, r_min = 0;
  // The rough base chosen before the soil was changed (coupling/improve.cpp sets it before an improve zone takes its
  // discs, so that the base is the host soil's and no zone disc becomes a prescribed base disc): shake_setup fixes
  // these discs (ids). Unset: shake_setup chooses the lowest layer by position at the shake's start.
  std::optional<std::vector<int>> rough_base;
};

struct PackReport {
  double porosity = 0;  // measured away from the walls
  long discs = 0;
};

struct SettleReport {
  double ratio = 0, time = 0, K0 = 0;
  double iwan_ratio = -1, iwan_time = 0;  // the Iwan equilibrium (stages.settle.iwan_equilibrium), -1: not run
  std::vector<dem::StressBand> bands;  // free-field σ' profile (middle third in x)
};

struct ShakeSetup {
  int fixed_discs = 0;
};

Built build_model(const Plan& plan, int threads);
PackReport pack_stage(Built& b, const Plan& plan);
SettleReport settle_stage(Built& b, const Plan& plan);
ShakeSetup shake_setup(Built& b, const Plan& plan);
// The discs (ids) the rough base would take now: with stages.shake.rough_base != "none", every disc whose lowest point
// lies within 2 r_max above the lowest point of the base group's walls (dem::Model::fix_lowest_layer's rule), sorted;
// empty for rough_base = "none"; nullopt when the base group has no walls (fix_lowest_layer refuses that at the shake).
std::optional<std::vector<int>> rough_base_choice(const Built& b, const Plan& plan);
// The shake's base motion: a sine built from the case, or the plan's file motion (read once, when
// the plan was made, or carried by the checkpoint).
BaseMotion make_motion(const Plan& plan, double duration, double dt);
// Reads and processes the case's motion file; `digest` (if given) gets io::digest of its bytes.
BaseMotion motion_from_file(const io::CaseFile& cs, const io::CaseMotionSpec& motion, double duration,
                            std::string* digest = nullptr);

}  // namespace ryudo::coupling
