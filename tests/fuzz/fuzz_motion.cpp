// libFuzzer target: the ground-motion readers (AT2, eqsig, DEEPSOIL, CSV), the first input byte
// choosing the format. Bad input must come out as ryudo::InputError, never as a crash or a hang.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "io/motion.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* kFormats[] = {"auto", "at2", "eqsig", "deepsoil", "csv"};
  const std::string fmt = kFormats[data[0] % 5];
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    auto rec = ryudo::io::parse_motion(text, "fuzz.dat", fmt);
    (void)rec;
  } catch (const ryudo::Error&) {
  }
  return 0;
}
