// ryudo motion info FILE        : dt, duration, PGA and its time, predominant frequency, Arias, D5-95
// ryudo motion process FILE -o OUT.csv [--window 25] [--window-start S] [--scale-to-pga A | --scale F]
//                                      [--polarity -1] [--baseline cubic|none] [--dt STEP] [--json P.json]
#include <fmt/format.h>

#include <cmath>

#include "app/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/motion.hpp"

namespace {
struct Opts {
  std::string file, format = "auto", units = "auto";
  // process
  std::string out, json, stand_in_for, baseline = "cubic";
  double window = 25, window_start = -1, scale_to_pga = 0, scale_to_pga_gal = 0, scale = 1, taper = 1.0, dt = 0;
  int polarity = 1;
};
Opts o;

void add_common(CLI::App* c) {
  c->add_option("file", o.file, "ground-motion file (AT2, eqsig, DEEPSOIL, CSV)")->required();
  c->add_option("--format", o.format, "auto | at2 | eqsig | deepsoil | csv")->capture_default_str();
  c->add_option("--units", o.units, "auto (the file's) | m/s2 | gal | g")->capture_default_str();
}

int info() {
  using namespace ryudo::io;
  const auto rec = read_motion(o.file, o.format, o.units);
  const auto s = motion_stats(rec.acc, rec.dt);
  const size_t nwin = size_t(std::llround(25.0 / rec.dt)) + 1;
  const size_t w0 = max_arias_window_start(rec.acc, rec.dt, nwin);
  fmt::print("file          {}\n", rec.file.string());
  fmt::print("format        {} (units in file: {})\n", rec.format, rec.units);
  fmt::print("component     {}\n", rec.component);
  fmt::print("dt            {:g} s\n", rec.dt);
  fmt::print("points        {}\n", rec.acc.size());
  fmt::print("duration      {:.4f} s\n", s.duration_s);
  fmt::print("PGA           {:.6g} m/s2 = {:.5g} gal = {:.5g} g ({}) at t = {:.3f} s\n", s.pga_m_per_s2,
             s.pga_m_per_s2 * 100, s.pga_m_per_s2 / kGravity, s.pga_signed < 0 ? "negative" : "positive", s.t_pga_s);
  fmt::print("PGV, PGD      {:.5g} m/s, {:.5g} m (uncorrected integrals)\n", s.pgv_m_per_s, s.pgd_m);
  fmt::print("f at max FAS  {:.3f} Hz raw, {:.3f} Hz after 0.2 Hz smoothing\n", s.f_peak_raw_hz, s.f_peak_smooth_hz);
  fmt::print("Arias         {:.6g} m/s\n", s.arias_m_per_s);
  fmt::print("D5-95         {:.3f} s (t5 = {:.3f} s, t95 = {:.3f} s)\n", s.d5_95_s, s.t5_s, s.t95_s);
  if (nwin < rec.acc.size())
    fmt::print("25 s window   of maximum Arias intensity starts at {:.3f} s\n", rec.dt * double(w0));
  else
    fmt::print("25 s window   the record is shorter than 25 s: the whole record\n");
  return 0;
}

int process() {
  using namespace ryudo::io;
  MotionSpec sp;
  sp.file = o.file;
  sp.format = o.format;
  sp.units = o.units;
  sp.window_s = o.window;
  sp.window_start_s = o.window_start;
  if (o.scale_to_pga > 0 && o.scale_to_pga_gal > 0)
    throw ryudo::InputError("", "--scale-to-pga / --scale-to-pga-gal", "both given", "one target");
  sp.scale_to_pga_m_per_s2 = o.scale_to_pga_gal > 0 ? o.scale_to_pga_gal / 100.0 : o.scale_to_pga;
  sp.scale = o.scale;
  sp.polarity = o.polarity;
  sp.baseline = o.baseline;
  sp.taper_s = o.taper;
  if (!(o.dt >= 0) || !std::isfinite(o.dt))
    throw ryudo::InputError("", "--dt", fmt::format("{}", o.dt), "a resampling step > 0 s (0 = the record's)");
  auto m = process_motion(sp);
  m.provenance.stand_in = !o.stand_in_for.empty();
  m.provenance.stand_in_for = o.stand_in_for;
  const auto& p = m.provenance;
  fmt::print("file          {} ({})\n", p.file, p.component);
  fmt::print("window        {} from {:.3f} s, {:.3f} s long ({:.1f} % of the record's Arias intensity)\n",
             p.window_rule, p.window_start_s, p.window_length_s, 100 * p.window_arias_fraction);
  fmt::print("baseline      {} (taper {:g} s); after the cubic fit: end v = {:.3e} m/s, end d = {:.3e} m\n",
             p.baseline, p.taper_s, p.residual_end_velocity_after_fit_m_per_s, p.residual_end_displacement_after_fit_m);
  if (p.baseline == "cubic")
    fmt::print("end closure   peak correction {:.3e} m/s2 (v(T) = d(T) = 0)\n", p.end_closure_peak_m_per_s2);
  fmt::print("scale         {} x {:.6g}, polarity {:+d}\n", p.scale_rule, p.scale_factor, p.polarity);
  fmt::print("result        PGA {:.6g} m/s2 ({:.5g} gal) at {:.3f} s, PGV {:.4g} m/s, PGD {:.4g} m\n",
             p.pga_signed_m_per_s2, p.pga_signed_m_per_s2 * 100, p.t_pga_s, p.pgv_m_per_s, p.pgd_m);
  fmt::print("residual end  v = {:.3e} m/s, d = {:.3e} m\n", p.residual_end_velocity_m_per_s,
             p.residual_end_displacement_m);
  if (o.dt > 0) {
    // resampled to the DEM step: exact values of the piecewise-linear acceleration and its integrals
    ProcessedMotion r;
    r.dt = o.dt;
    r.provenance = m.provenance;
    const double kd = std::floor(m.duration() / o.dt + 1e-9);
    if (!(kd + 1 <= double(kMaxMotionSamples)))
      throw ryudo::InputError("", "--dt", fmt::format("{:g} s gives {:.3g} samples over the {:g} s motion", o.dt, kd + 1, m.duration()),
                              fmt::format("a step giving at most {} samples (≥ {:.3g} s)", kMaxMotionSamples,
                                          m.duration() / double(kMaxMotionSamples - 1)));
    const size_t k = size_t(kd);
    for (size_t i = 0; i <= k; ++i) {
      const double t = o.dt * double(i);
      r.acc.push_back(m.accel_at(t));
      r.vel.push_back(m.vel_at(t));
      r.disp.push_back(m.disp_at(t));
    }
    ryudo::write_file_atomic(o.out, motion_csv(r));
    fmt::print("resampled     to dt = {:g} s ({} points)\n", o.dt, r.size());
  } else {
    ryudo::write_file_atomic(o.out, motion_csv(m));
  }
  fmt::print("wrote         {}\n", o.out);
  if (!o.json.empty()) {
    ryudo::write_file_atomic(o.json, to_json(m.provenance) + "\n");
    fmt::print("wrote         {}\n", o.json);
  }
  return 0;
}

ryudo::app::CommandRegistrar reg("motion", [](CLI::App& root) {
  auto* sub = root.add_subcommand("motion", "ground motions: summary measures and processing");
  sub->require_subcommand(1);
  auto* i = sub->add_subcommand("info", "dt, duration, PGA and its time, predominant frequency, Arias, D5-95");
  add_common(i);
  auto* p = sub->add_subcommand("process", "window, baseline-correct, scale and flip a record; write a CSV");
  add_common(p);
  p->add_option("-o,--out", o.out, "output CSV (time_s,accel_m_per_s2,vel_m_per_s,disp_m)")->required();
  p->add_option("--json", o.json, "also write the provenance record as JSON");
  p->add_option("--window", o.window, "window length in s (0 = whole record)")->capture_default_str();
  p->add_option("--window-start", o.window_start, "window start in s (-1 = maximum Arias intensity)")
      ->capture_default_str();
  p->add_option("--scale-to-pga", o.scale_to_pga, "target PGA in m/s2 (0 = none)");
  p->add_option("--scale-to-pga-gal", o.scale_to_pga_gal, "target PGA in gal (0 = none)");
  p->add_option("--scale", o.scale, "plain scale factor")->capture_default_str();
  p->add_option("--polarity", o.polarity, "+1 or -1")->capture_default_str();
  p->add_option("--baseline", o.baseline, "cubic | none")->capture_default_str();
  p->add_option("--taper", o.taper, "cosine taper length at each end in s")->capture_default_str();
  p->add_option("--dt", o.dt, "resample the output to this step in s (0 = the record's)");
  p->add_option("--stand-in-for", o.stand_in_for, "mark the record as a stand-in for this (recorded in provenance)");
  return [i, p]() -> int {
    if (i->parsed()) return info();
    if (p->parsed()) return process();
    return 2;
  };
});
}  // namespace
