#pragma once
// The ground-calibration file a case names by `ground.file` (docs/case-format.md, "The ground-
// calibration file"): per material and radius, the contact parameters a calibration sets, its targets
// (G, τ_f, N_L at R_L20), the seed means and standard errors it reached, the seeds, the commit and the
// date. It is written by hand or by io::ground_toml (for `ryudo calibrate --case`, #20 item 3, not in this
// version yet); the run reads it here, checks it key by key (file, key and
// line in every error) and applies it to the case's materials: the calibration's values replace the
// case file's, a `--set` on one of them replaces the calibration's (and the material then runs off
// its calibration). Only io parses it.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/case.hpp"
#include "io/spec_material.hpp"

namespace ryudo::io {

// One calibrated (material, radius).
struct GroundCalibration {
  std::string where;  // "calibration[2]": the entry in the file (messages)
  int line = 0;       // the line of its `material` key
  std::string material, law;
  double radius = 0;              // R̄ (m) it holds for
  std::optional<double> sigma_v;  // σ'v of the element test (Pa)
  std::vector<long long> seeds;
  std::string commit, date;
  std::optional<double> cpu_s;  // CPU time of the calibration (s)
  // The fabric of the element the entry was measured on: how its column's discs were placed before they settled
  // (coupling::SimpleShearSpec::pack_placement, the cases' stages.pack.placement), "random" or "stratified". Absent in the
  // file: "random" (the packer's start of every entry written before the key existed). A case whose stages.pack.placement
  // differs runs the material uncalibrated: G and N_L of the same contacts differ between the two fabrics
  // (docs/effective-stress.md §10.25).
  std::optional<std::string> pack_placement;
  std::string fabric() const { return pack_placement.value_or("random"); }  // the fabric, absent read as random
  struct Value {
    std::string key;  // materials.*.<key>
    double value = 0;
    int line = 0;
  };
  std::vector<Value> set;  // the contact parameters it sets, in file order
  double target_G = 0, target_tau = 0;
  std::optional<double> target_R_L20, target_N_L;
  double G_mean = 0, G_se = 0, tau_mean = 0, tau_se = 0;  // achieved: seed mean and standard error
  std::optional<double> N_L_mean, N_L_se;
  std::optional<long long> N_L_censored;  // seeds that did not liquefy within the test's cycle cap
  std::vector<long long> N_L_seeds;       // the seeds of N_L and N_L_se when they differ from `seeds` (empty: `seeds`)
  // How N_L was estimated (achieved.N_L_estimate). Absent: N_L is the arithmetic seed mean with a censored seed at the cap (a
  // lower bound when N_L_censored > 0). "lognormal_mle" (docs/effective-stress.md §10.19): N_L = exp(μ̂ + σ̂²/2) of ln N ~
  // Normal(μ, σ²) fitted by maximum likelihood with the censored seeds right-censored at N_L_cap, N_L_se its delta-method
  // standard error; then N_L_cap and N_L_sigma_ln (σ̂) are required and the figures beside it are reported.
  std::optional<std::string> N_L_estimate;
  std::optional<double> N_L_cap;             // the cyclic tests' cycle cap (where a seed is censored)
  std::optional<double> N_L_sigma_ln;        // σ̂ of ln N (the fit)
  std::optional<double> N_L_liquefied_mean;  // beside it: the arithmetic mean of the liquefied seeds
  std::optional<double> N_L_lower_bound;     // the arithmetic mean with the censored seeds at the cap
  std::optional<double> N_L_median;          // the median, censored seeds at the cap
  std::optional<double> N_L_sd_ln;           // the sample sd of ln N of the liquefied seeds
  std::optional<double> N_L_ppcc;            // the probability-plot correlation of the liquefied seeds' ln N (the model check)
  // the same seeds under a censored Weibull (information, docs/effective-stress.md §10.21): its mean λΓ(1 + 1/k) by maximum
  // likelihood, and the Weibull plot's correlation
  std::optional<double> N_L_weibull_mean;
  std::optional<double> N_L_weibull_ppcc;
  // material keys the calibration holds for besides its law and radius (absent: not checked)
  struct Condition {
    std::string key;            // materials.*.<key>
    std::vector<double> nums;   // a number (one element) or an array of numbers
    std::optional<std::string> str;
    std::optional<bool> flag;
    std::string text;           // as written, for messages
    int line = 0;
  };
  std::vector<Condition> conditions;
};

struct GroundFile {
  std::string file;    // the path it was read from
  std::string text;    // its bytes (checkpoints carry them: a resume opens no file)
  std::string sha256;  // of the bytes (what `sha256sum FILE` prints)
  std::string case_file;  // the optional `case` key: the case it was calibrated for (not checked)
  std::vector<GroundCalibration> entries;
};

// The material keys a calibration may set: the contact parameters (each checked against its case
// schema row: unit, range, plausible range).
const std::vector<std::string>& ground_settable_keys();

GroundFile parse_ground(const std::string& text, const std::string& file);
// The file as TOML text in the documented layout (numbers in their shortest round-trip form, so
// parse_ground gives the same values back): the writer for `ryudo calibrate --case` (#20 item 3).
std::string ground_toml(const GroundFile& g);
// Puts `e` into `g`: in place of the entry with the same material and radius, else at the end.
void put_calibration(GroundFile& g, GroundCalibration e);
GroundFile read_ground(const std::filesystem::path& path);
// The file the case names by ground.file (a file that cannot be read is refused naming the case's key),
// or nullopt when the case names none.
std::optional<GroundFile> read_case_ground(const CaseFile& cs);

// What a material of the case stands on.
struct MaterialGround {
  bool calibrated = false;
  int entry = -1;               // the entry applied (GroundFile::entries), -1: none at its radius
  std::string reason;           // why it is not calibrated ("" when it is)
  std::vector<std::string> notes;  // case keys the calibration replaced, --set keys that replaced it
};

// An entry whose achieved seed mean of G or τ_max is further than this from its target (relative) does not
// calibrate its material: the material runs uncalibrated, saying which (as the element calibration's tolerances).
inline constexpr double kAchievedTolerance = 0.10;
// An entry with a liquefaction target whose achieved seed-mean N_L(R_L20) is further than this (cycles) from its
// target N_L, or with a seed that did not liquefy (achieved.N_L_censored > 0: the mean is then a lower bound), does
// not calibrate its material either (#20 item 3: N_L = 20 ± 2; ryudo calibrate's --N-tol default is the same 2).
inline constexpr double kAchievedNLCycles = 2.0;
// An entry whose N_L is the log-normal estimate (achieved.N_L_estimate = "lognormal_mle", session 16's decision 1) calibrates
// its material with censored seeds, while at most this share of the seeds of N_L is censored, the estimate's standard error is
// at most kAchievedNLse cycles and N_L stands on at least kAchievedNLSeeds seeds (with the N_L rule above).
inline constexpr double kAchievedNLCensoredShare = 0.10;
inline constexpr double kAchievedNLse = 2.0;
inline constexpr long long kAchievedNLSeeds = 40;
inline constexpr const char* kNLEstimateLognormal = "lognormal_mle";

// Applies the calibration to the materials (read_materials' order) and says, per material, whether it
// runs on its calibration (not when: a --set of a calibrated key, a target or condition the case's layer does not
// match, a layer with R_L20 and an entry without a liquefaction target, an achieved G or τ_max off its target, an achieved N_L
// off its target or with censored seeds; with the log-normal estimate: more than the censored share, se or too few seeds; an
// entry measured on another fabric than the case's stages.pack.placement). Refused (InputError, before any work): an entry for a material the case
// lacks, an entry whose law is not the case's, two entries for one (material, radius), and with
// ground.required = true a material without a calibration for the radius it runs at.
std::vector<MaterialGround> apply_ground(const CaseFile& cs, const GroundFile& g, std::vector<MaterialSpec>& mats);

}  // namespace ryudo::io
