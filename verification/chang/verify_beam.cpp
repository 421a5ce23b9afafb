// ryudo verify beam: the beam FE against closed forms — a cantilever with a tip load (exact with
// one element, also on an inclined axis), and the natural frequencies of a simply supported beam
// from Newmark free vibration (Δt = T₃/100, ≥ 20 periods of mode 1, Hann window, ×8 zero padding,
// parabolic peak interpolation) against the analytic values and the generalised eigenproblem.
#include <fmt/format.h>

#include "beam/section.hpp"
#include "verification/chang/beam_checks.hpp"
#include "verification/report.hpp"

namespace ryudo::verification {
namespace {

VerifyRegistrar reg("beam", "beam FE: cantilever tip load, simply supported beam frequencies (Newmark + FFT)",
                    [](Report& r) {
                      const double P = 1.0e5, L = 10.0, EI = beam::kTable5_EI;
                      for (double dir : {0.0, -M_PI / 2, 0.7}) {
                        const auto c = cantilever(P, L, EI, 1, dir);
                        const std::string n = fmt::format("beam/cantilever 1 element axis {:.3f} rad", dir);
                        r.check(n, "tip deflection PL^3/3EI", c.w_tip, c.w_exact, 1e-12);
                        r.check(n, "tip slope PL^2/2EI", c.theta_tip, c.theta_exact, 1e-12);
                        r.check(n, "root moment PL", c.M_root, c.M_root_exact, 1e-12);
                        r.check(n, "root shear -P", c.V_root, c.V_exact, 1e-12);
                      }
                      for (int n_el : {20, 40}) {
                        const auto fv = ss_free_vibration(n_el, 25, 100);
                        const std::string n = fmt::format("beam/ss-frequencies n={} dt=T3/100", n_el);
                        r.info(n, "steps", fv.steps);
                        r.info(n, "periods of mode 1", fv.periods_mode1);
                        r.check(n, "peaks found", fv.f_newmark.size(), 3, 0);
                        for (size_t m = 0; m < 3 && m < fv.f_newmark.size(); ++m) {
                          r.check(n, fmt::format("f{} Newmark+FFT vs analytic [Hz]", m + 1), fv.f_newmark[m],
                                  fv.f_exact[m], 5e-3);
                          r.check(n, fmt::format("f{} Newmark+FFT vs eigenproblem [Hz]", m + 1), fv.f_newmark[m],
                                  fv.f_eigen[m], 5e-3);
                          r.check(n, fmt::format("f{} eigenproblem vs analytic [Hz]", m + 1), fv.f_eigen[m],
                                  fv.f_exact[m], 5e-3);
                        }
                        // average acceleration conserves the energy of a linear undamped system
                        r.check_abs(n, "max |E/E0 - 1|", fv.energy_drift, 0, 1e-9);
                      }
                    });

}  // namespace
}  // namespace ryudo::verification
