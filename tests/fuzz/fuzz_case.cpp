// libFuzzer target: the case-file parser and validator (TOML, schema, ranges, unit hints).
// Bad input must come out as ryudo::InputError, never as a crash, a hang or another exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "io/case.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    auto cs = ryudo::io::CaseFile::parse(text, "/nonexistent/fuzz/case.toml");
    (void)cs.resolved_toml();
    (void)cs.name();
  } catch (const ryudo::Error&) {
  }
  return 0;
}
