// `ryudo verify motions`: every motion file of shared/data/ground_motions reads with the dt, point
// count and PGA its PROVENANCE.md states; the processed dike-case inputs end at rest.
#include <fmt/format.h>

#include <cmath>

#include "io/motion.hpp"
#include "io/paths.hpp"
#include "verification/report.hpp"
#include "verification/spectra/motion_refs.hpp"

namespace ryudo::verification {
namespace {

// Bounds on the processed motion's end state (docs/motions.md): 1 µm/s and 1 µm.
constexpr double kEndVelTol = 1e-6, kEndDispTol = 1e-6;

void readers(Report& rep) {
  const auto root = io::shared_root() / "data" / "ground_motions";
  for (const auto& r : motion_refs()) {
    const auto rec = io::read_motion(root / r.path, "auto", r.units);
    const auto st = io::motion_stats(rec.acc, rec.dt);
    const std::string c = std::string("motions/") + std::filesystem::path(r.path).filename().string();
    rep.check(c, "PGA (gal) vs PROVENANCE", st.pga_m_per_s2 * 100.0, r.pga_gal, kPgaRelTol);
    rep.check(c, "dt (s)", rec.dt, r.dt_s, 1e-9);
    rep.check(c, "NPTS", double(rec.acc.size()), double(r.npts), 0.0);
    if (r.sign != 0)
      rep.check_true(c, "sign of the PGA sample", (st.pga_signed > 0 ? 1 : -1) == r.sign, st.pga_signed > 0 ? 1 : -1,
                     r.sign);
    rep.info(c, "t at PGA (s)", st.t_pga_s, r.t_pga_s);
    rep.info(c, "D5-95 (s)", st.d5_95_s, r.d5_95_s);
    rep.info(c, "f at max raw FAS (Hz)", st.f_peak_raw_hz, r.f_fas_raw_hz);
  }
}

void dike_inputs(Report& rep) {
  const auto root = io::shared_root() / "data" / "ground_motions";
  // Yodo-gawa stand-in: 25 s window of maximum Arias intensity, scaled to 138 gal (decisions.md E).
  io::MotionSpec y;
  y.file = root / "eqsig_test_motion" / "test_motion_dt0p01.txt";
  y.units = "m/s2";
  y.scale_to_pga_m_per_s2 = 1.38;
  const auto ym = io::process_motion(y);
  // Kobe stand-in: NIS090, whole 25 s of maximum Arias, scaled to the paper's 717 gal.
  io::MotionSpec k;
  k.file = root / "kobe_1995" / "NIS090.AT2";
  k.scale_to_pga_m_per_s2 = 7.17;
  const auto km = io::process_motion(k);
  for (const auto* m : {&ym, &km}) {
    const auto& p = m->provenance;
    const std::string c = "motions/processed_" + std::filesystem::path(p.file).stem().string();
    rep.check_abs(c, "end velocity (m/s)", p.residual_end_velocity_m_per_s, 0.0, kEndVelTol);
    rep.check_abs(c, "end displacement (m)", p.residual_end_displacement_m, 0.0, kEndDispTol);
    rep.info(c, "end velocity after the cubic fit alone (m/s)", p.residual_end_velocity_after_fit_m_per_s);
    rep.info(c, "end displacement after the cubic fit alone (m)", p.residual_end_displacement_after_fit_m);
    rep.info(c, "window start (s)", p.window_start_s);
    rep.info(c, "window length (s)", p.window_length_s);
    rep.info(c, "window Arias fraction", p.window_arias_fraction);
    rep.info(c, "scale factor", p.scale_factor);
    rep.check(c, "PGA after scaling (m/s2)", p.pga_m_per_s2, p.target_pga_m_per_s2, 1e-12);
    rep.info(c, "PGD (m)", p.pgd_m);
  }
}

void run(Report& rep) {
  readers(rep);
  dike_inputs(rep);
}

VerifyRegistrar reg("motions", "the 16 motion files read with their PROVENANCE PGA; processed dike inputs end at rest",
                    run);

}  // namespace
}  // namespace ryudo::verification
