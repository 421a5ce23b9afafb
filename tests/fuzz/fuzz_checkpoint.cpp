// libFuzzer target: the checkpoint reader. The first input byte chooses the layer: odd, the
// container (header, sections, CRCs, end marker) and the sections it holds; even, a section's
// payload with the checksums out of the way: bit 1 clear, the DEM state (read_state: every length,
// index and table size checked before use); bit 1 set, the piles extension's state (ext.piles:
// the pile models of tests/reliability/pile_resume.toml read in place). Bad input must come out as
// ryudo::InputError, never as a crash or an allocation beyond the input.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "core/error.hpp"
#include "core/log.hpp"
#include "coupling/extension.hpp"
#include "coupling/plan.hpp"
#include "coupling/stages.hpp"
#include "dem/model.hpp"
#include "io/case.hpp"
#include "io/checkpoint.hpp"

namespace {

// The piles extension of the reduced pile case, built once (its models are read into in place).
struct PileCase {
  ryudo::io::CaseFile cs = ryudo::io::CaseFile::load(RYUDO_SOURCE_DIR "/tests/reliability/pile_resume.toml");
  ryudo::coupling::Plan plan = ryudo::coupling::make_plan(cs);
  std::vector<std::unique_ptr<ryudo::coupling::RunExtension>> ext = ryudo::coupling::make_extensions(plan);
  ryudo::coupling::Built b;
};
void load_piles(const std::string& bytes) {
  static PileCase* pc = new PileCase;
  pc->ext.at(0)->load_state(pc->b, pc->plan, bytes);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    if (data[0] & 1) {
      auto cp = ryudo::io::parse_checkpoint(bytes, "fuzz.bin", ryudo::dem::Model::state_signature());
      auto it = cp.sections.find("model");
      if (it != cp.sections.end()) {
        ryudo::dem::Model m;
        m.read_state(it->second, "fuzz.bin");
      }
      it = cp.sections.find("ext.piles");
      if (it != cp.sections.end()) load_piles(it->second);
    } else if (data[0] & 2) {
      load_piles(bytes);
    } else {
      ryudo::dem::Model m;
      m.read_state(bytes, "fuzz.bin");
      (void)m.write_state();
    }
  } catch (const ryudo::Error&) {
  }
  return 0;
}
