#pragma once
// The element test of a case's layer as `ryudo calibrate --case` runs it (docs/effective-stress.md §10.8–10.10): the element
// cut from a settled periodic column (coupling::layer_element_spec, preparation "column", `width` × 6 m, σ'v = σ_ini at
// mid-height, gravity on) with the layer's contact keys and a calibration's values applied on top (contact_G_factor,
// rolling_friction, tan_phi_max, kn_N_per_m, …: the keys of a ground file's [calibration.set]).
//   - drained (the law's iwan_dry twin): the small-strain G and the peak τ;
//   - with the layer's sand law (iwan_sand: its K_Pa, K_pp_Pa, α, β, γ_tv, m_v, energy, …): the stress-controlled cyclic test
//     at R_L20 whose seed-mean N_L the α stage brings to 20.
#include <string>
#include <utility>
#include <vector>

#include "coupling/simple_shear.hpp"
#include "io/specimen.hpp"

namespace ryudo::verification::element {

using CalibrationSet = std::vector<std::pair<std::string, double>>;  // key, value (rolling_friction is the spec's μ_r)

// The drained element (law iwan_dry) with `set` applied.
coupling::SimpleShearSpec case_element(const io::LayerMaterial& lm, const std::string& source, double sigma_v, double width,
                                       const CalibrationSet& set);

// The same element with the layer's sand law: law iwan_sand, K_Pa, K_pp_Pa, β, γ_tv and the pore-law options from `em` (the
// same table as `lm`), α = `alpha`; `set` (which may carry beta or gamma_tv) applied last. The test: `frequency` Hz, at most
// `max_cycles` cycles. Refuses (InputError naming the file and key) a layer whose law is not iwan_sand.
coupling::SimpleShearCase case_cyclic_element(const io::LayerMaterial& lm, const io::ElementMaterial& em, const std::string& source,
                                              double width, const CalibrationSet& set, double alpha, double frequency, int max_cycles);

}  // namespace ryudo::verification::element
