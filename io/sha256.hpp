#pragma once
// SHA-256 (FIPS 180-4) of a byte string, as 64 lower-case hex digits: the identity of an input file a
// result depends on (the ground-calibration file), the same figure `sha256sum FILE` prints.
#include <string>

namespace ryudo::io {

std::string sha256_hex(const std::string& bytes);

}  // namespace ryudo::io
