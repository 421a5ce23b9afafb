// libFuzzer target: the checkpoint reader. The first input byte chooses the layer: the container
// (header, sections, CRCs, end marker), or the DEM state inside it with the checksums out of the
// way (read_state on the raw bytes: every length, index and table size checked before use). Bad
// input must come out as ryudo::InputError, never as a crash or an allocation beyond the input.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "dem/model.hpp"
#include "io/checkpoint.hpp"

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
    } else {
      ryudo::dem::Model m;
      m.read_state(bytes, "fuzz.bin");
      (void)m.write_state();
    }
  } catch (const ryudo::Error&) {
  }
  return 0;
}
