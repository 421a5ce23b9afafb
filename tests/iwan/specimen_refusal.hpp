// Whether building a DEM simple-shear specimen is refused with an input error that names `key`
// (the specimen tests' bad-value checks).
#pragma once
#include <string>

#include "core/error.hpp"
#include "coupling/simple_shear.hpp"

namespace ryudo::test {
inline bool specimen_refused(const coupling::SimpleShearSpec& s, const std::string& key) {
  try {
    coupling::build_specimen(s);
  } catch (const InputError& e) {
    return std::string(e.what()).find(key) != std::string::npos;
  }
  return false;
}
}  // namespace ryudo::test
