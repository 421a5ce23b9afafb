// libFuzzer target: the .geo whitelist reader (io/geo_script.hpp) and, for a text it accepts, the
// geometry built through gmsh's API from the parsed entities (io/geometry.cpp). Bad input must come
// out as ryudo::InputError, never as a crash, a hang or another exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "io/geo_script.hpp"
#include "io/geometry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto geo = ryudo::io::parse_geo(text, "fuzz.geo");
    (void)ryudo::io::build_geometry(geo, "fuzz.geo");
  } catch (const ryudo::Error&) {
  }
  return 0;
}
