#pragma once
// Piles in the DEM soil: Euler–Bernoulli beams carrying proxy discs (see docs and theory §5.3).
#include <memory>

#include "coupling/extension.hpp"

namespace ryudo::coupling {

// nullptr when the case has no [piles.*] table.
std::unique_ptr<RunExtension> make_piles(const Plan& plan);

}  // namespace ryudo::coupling
