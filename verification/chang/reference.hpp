#pragma once
// A printed reference value from theory.md: its tolerance follows the brief's rule — relative 1e-6
// where 7 or more significant figures are printed, otherwise half a unit in the last printed digit.
#include <string>

namespace ryudo::verification {

struct Printed {
  double value = 0;
  double rel_tol = 0;
};

Printed printed(const std::string& text);

}  // namespace ryudo::verification
