#pragma once
// Run extensions: structures that live beside the DEM soil (piles, later sheet piles, parapets)
// and take part in the run at fixed points. The pipeline calls each hook once per stage or once per
// time step (never per contact).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "coupling/plan.hpp"
#include "io/json.hpp"

namespace ryudo::coupling {

struct Built;

class RunExtension {
 public:
  virtual ~RunExtension() = default;
  virtual const char* name() const = 0;
  // After settling (F_b0 stored): install the structure (proxy discs, bonds, modifiers).
  virtual void install(Built& b, const Plan& plan) = 0;
  // A quasi-static stage of its own (e.g. a pile head load), run after install when enabled.
  virtual void load_stage(Built& b, const Plan& plan, const std::filesystem::path& out_dir) {}
  // Every DEM step of the shake stage: before the contact forces (set proxy velocities) and after
  // the step (read proxy forces, advance the structure).
  virtual void pre_force(Built& b, double t) {}
  virtual void post_step(Built& b, double t) {}
  // At each output time and at the end.
  virtual void record(Built& b, double t, const std::filesystem::path& out_dir) {}
  virtual void finish(Built& b, const std::filesystem::path& out_dir, io::JsonObject& summary) {}
  // Checkpoints: the structure's state as bytes, and back (after the model's state is restored,
  // instead of install). false: this extension cannot be checkpointed (no checkpoint is written
  // while it is installed).
  virtual bool save_state(const Built& b, std::string& out) const { return false; }
  virtual bool load_state(Built& b, const Plan& plan, const std::string& in) { return false; }
};

// The extensions a plan asks for (piles when the case has [piles.*] tables).
std::vector<std::unique_ptr<RunExtension>> make_extensions(const Plan& plan);

}  // namespace ryudo::coupling
