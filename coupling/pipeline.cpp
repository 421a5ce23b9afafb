#include "coupling/pipeline.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/memory.hpp"
#include "core/timer.hpp"
#include "coupling/base_motion.hpp"
#include "coupling/extension.hpp"
#include "coupling/plan.hpp"
#include "coupling/stages.hpp"
#include "dem/model.hpp"
#include "io/json.hpp"
#include "io/vtu.hpp"
#include "ryudo/version.hpp"

namespace ryudo::coupling {

namespace {

// Disc snapshots as VTU + the PVD series.
class Snapshots {
 public:
  // `porosity`: the assembly's porosity, for the disc's cell area πR²/(1−n) of the mean stress
  Snapshots(const std::filesystem::path& dir, double porosity)
      : dir_(dir), pvd_(dir / "particles.pvd"), solid_fraction_(1.0 - porosity) {}
  void set_porosity(double n) { solid_fraction_ = 1.0 - n; }
  void write(const dem::Model& m, const std::vector<double>& x_ref, const std::vector<double>& y_ref,
             const std::vector<double>& u_ratio) {
    const size_t n = m.size();
    std::vector<double> r(n), vel(3 * n), disp(3 * n), om(n), sig(n, 0.0), ur(n, 0.0);
    std::vector<int32_t> mat(n), reg(n), ids(n);
    for (size_t s = 0; s < n; ++s) {
      const int id = m.id(s);
      r[s] = m.radius()[s];
      vel[3 * s] = m.vx()[s];
      vel[3 * s + 1] = m.vy()[s];
      disp[3 * s] = x_ref.empty() ? 0 : m.x()[s] - x_ref[id];
      disp[3 * s + 1] = y_ref.empty() ? 0 : m.y()[s] - y_ref[id];
      om[s] = m.omega()[s];
      mat[s] = m.material()[s];
      reg[s] = m.region()[s];
      ids[s] = id;
      if (!u_ratio.empty()) ur[s] = u_ratio[id];
    }
    // mean stress per disc (Love–Weber over the disc's cell area πR²/(1−n)), compression +
    for (const auto& c : m.contacts()) {
      const size_t si = m.slot(c.id_i);
      sig[si] += c.fn * m.radius()[si];
      if (c.id_j >= 0) {
        const size_t sj = m.slot(c.id_j);
        sig[sj] += c.fn * m.radius()[sj];
      }
    }
    for (size_t s = 0; s < n; ++s) sig[s] /= 2.0 * M_PI * r[s] * r[s] / solid_fraction_;
    const std::string rel = fmt::format("vtu/particles_{:05d}.vtu", count_++);
    io::write_vtu(dir_ / rel, m.x(), m.y(),
                  {{"radius_m", 1, r}, {"velocity_m_per_s", 3, vel}, {"displacement_m", 3, disp},
                   {"omega_rad_per_s", 1, om}, {"u_ratio", 1, ur}, {"sigma_mean_Pa", 1, sig}},
                  {{"material", mat}, {"region", reg}, {"id", ids}});
    pvd_.add(m.time(), rel);
  }

 private:
  std::filesystem::path dir_;
  io::PvdSeries pvd_;
  int count_ = 0;
  double solid_fraction_;
};

// history.csv, kept in memory and rewritten atomically at each flush.
class History {
 public:
  explicit History(std::filesystem::path p) : path_(std::move(p)) {
    text_ =
        "time_s,stage,kinetic_energy_J_per_m,unbalanced_ratio,contacts,base_disp_x_m,base_vel_x_m_per_s,"
        "base_acc_x_m_per_s2,crest_settlement_max_m,crest_settlement_mean_m,crest_dx_m,u_ratio_max,u_ratio_mean\n";
  }
  void row(const std::string& line) { text_ += line + "\n"; }
  void flush() { write_file_atomic(path_, text_); }

 private:
  std::filesystem::path path_;
  std::string text_;
};

std::string opt_num(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : ""; }

}  // namespace

int run_case(const io::CaseFile& cs, const RunOptions& opt) {
  Stopwatch wall;
  Plan plan = make_plan(cs);
  const std::string name = cs.name();
  const auto dir = opt.out_root / name;
  std::filesystem::create_directories(dir / "vtu");
  for (auto& e : std::filesystem::directory_iterator(dir / "vtu")) std::filesystem::remove(e.path());
  std::filesystem::remove(dir / "run.log");
  log::open_file(dir / "run.log");
  write_file_atomic(dir / "resolved.toml", cs.resolved_toml());
  int threads = opt.threads > 0 ? opt.threads : static_cast<int>(cs.integer("run.threads"));
  if (threads <= 0) threads = omp_get_max_threads();
  log::info("ryudo {} — case {} ({}), {} thread(s)", kVersion, name, cs.path().string(), threads);
  for (const auto& o : cs.overrides()) log::info("override: --set {}", o);

  // ---- build, pack, settle -------------------------------------------------------------------
  Built b = build_model(plan, threads);
  dem::Model& m = b.model;
  log::info("{}", plan.summary());
  Snapshots snaps(dir, plan.materials.front().porosity);
  History hist(dir / "history.csv");
  io::JsonObject sum;
  sum.set("version", kVersion);
  sum.set("case", name);
  sum.set("schema", 1);

  if (cs.flag("stages.pack.enabled")) {
    PackReport pr = pack_stage(b, plan);
    snaps.set_porosity(pr.porosity);
    sum.set("porosity_achieved", pr.porosity);
    snaps.write(m, {}, {}, {});
  }
  sum.set("dt_s", m.dt());
  sum.set("dt_crit_s", m.critical_dt());
  sum.set("dt_over_dt_crit", m.dt() / m.critical_dt());
  log::info("dt = {:.4g} s, dt_crit = {:.4g} s, dt/dt_crit = {:.3f}", m.dt(), m.critical_dt(), m.dt() / m.critical_dt());

  if (cs.flag("stages.settle.enabled")) {
    SettleReport sr = settle_stage(b, plan);
    sum.set("settle_unbalanced_ratio", sr.ratio);
    sum.set("settle_time_s", sr.time);
    sum.set("K0", sr.K0);
    hist.row(fmt::format("{:.6f},settle,{:.6g},{:.6g},{},0,0,0,,,,0,0", m.time(), m.kinetic_energy(), sr.ratio,
                         m.contact_count(true)));
    snaps.write(m, {}, {}, {});
  }

  // structures beside the soil (piles): installed on the settled ground
  auto exts = make_extensions(plan);
  for (auto& e : exts) {
    log::info("install: {}", e->name());
    e->install(b, plan);
  }
  if (cs.flag("stages.load.enabled"))
    for (auto& e : exts) e->load_stage(b, plan, dir);

  // reference positions for displacements (by stable id)
  int max_id = -1;
  for (size_t s = 0; s < m.size(); ++s) max_id = std::max(max_id, m.id(s));
  std::vector<double> x0(max_id + 1, 0.0), y0(max_id + 1, 0.0);
  for (size_t s = 0; s < m.size(); ++s) {
    x0[m.id(s)] = m.x()[s];
    y0[m.id(s)] = m.y()[s];
  }
  // crest discs: start within the crest window and in the top 2R of it
  std::vector<int> crest_ids;
  if (cs.has("outputs.crest")) {
    auto w = cs.nums("outputs.crest");
    if (w.size() != 2 || !(w[0] < w[1])) cs.fail("outputs.crest", "not [x_min, x_max]", "[x_min, x_max] with x_min < x_max");
    double top = -1e300, rmax = 0;
    for (size_t s = 0; s < m.size(); ++s)
      if (m.x()[s] >= w[0] && m.x()[s] <= w[1]) {
        top = std::max(top, m.y()[s] + m.radius()[s]);
        rmax = std::max(rmax, m.radius()[s]);
      }
    for (size_t s = 0; s < m.size(); ++s)
      if (m.x()[s] >= w[0] && m.x()[s] <= w[1] && m.y()[s] + m.radius()[s] >= top - 2 * rmax) crest_ids.push_back(m.id(s));
    if (crest_ids.empty()) cs.fail("outputs.crest", "no disc lies in the crest window", "a window over the crest");
  }
  double crest_max = NAN, crest_mean = NAN, crest_dx = NAN;
  auto crest_measure = [&]() {
    if (crest_ids.empty()) return;
    double mx = -1e300, sum_s = 0, sum_dx = 0;
    for (int id : crest_ids) {
      const size_t s = m.slot(id);
      const double settle = y0[id] - m.y()[s];
      mx = std::max(mx, settle);
      sum_s += settle;
      sum_dx += m.x()[s] - x0[id];
    }
    crest_max = mx;
    crest_mean = sum_s / crest_ids.size();
    crest_dx = sum_dx / crest_ids.size();
  };

  // ---- shake -----------------------------------------------------------------------------------
  if (cs.flag("stages.shake.enabled")) {
    double duration = plan.shake_duration;
    if (opt.t_end > 0) duration = std::min(duration, opt.t_end);
    BaseMotion motion = make_motion(cs, duration, m.dt());
    log::info("motion: {}", motion.description);
    sum.set("shake_duration_s", duration);
    sum.set("base_pga_m_per_s2", motion.pga());
    sum.set("motion", motion.description);
    if (!motion.file.empty()) sum.set("motion_file", motion.file);
    sum.set("motion_window_start_s", motion.window_start_s);
    sum.set("motion_scale", motion.scale);
    sum.set("motion_polarity", motion.polarity);
    sum.set("motion_stand_in", motion.stand_in);
    ShakeSetup sh = shake_setup(b, plan);
    sum.set("rough_base_discs", sh.fixed_discs);
    const double t0 = m.time();
    const double hint = cs.num("outputs.history_interval_s"), vint = cs.num("outputs.vtu_interval_s");
    double next_h = 0, next_v = vint > 0 ? vint : 1e300;
    log::Progress prog("shake", duration);
    const long steps0 = m.steps_done();
    m.set_pre_force_hook([&](dem::Model& mm) {
      const double t = mm.time() - t0;
      for (int g : b.moving_groups) mm.set_wall_group_velocity(g, {motion.vel_at(t), 0.0});
      for (auto& e : exts) e->pre_force(b, t);
    });
    auto record = [&](double t) {
      crest_measure();
      const auto es = m.effective_stress_summary();
      hist.row(fmt::format("{:.6f},shake,{:.6g},{:.6g},{},{:.9g},{:.9g},{:.9g},{},{},{},{:.6g},{:.6g}", t, m.kinetic_energy(),
                           m.unbalanced_ratio(), m.contact_count(true), motion.disp_at(t), motion.vel_at(t),
                           motion.acc_at(t), opt_num(crest_max), opt_num(crest_mean), opt_num(crest_dx), es.max_ratio,
                           es.mean_ratio));
    };
    record(0);
    long steps = m.run_until(t0 + duration, [&](dem::Model& mm) {
      const double t = mm.time() - t0;
      for (auto& e : exts) e->post_step(b, t);
      if (t + 1e-12 >= next_h) {
        record(t);
        next_h += hint;
      }
      if (t + 1e-12 >= next_v) {
        snaps.write(mm, x0, y0, mm.u_ratio_by_id());
        for (auto& e : exts) e->record(b, t, dir);
        hist.flush();
        next_v += vint;
      }
      prog.update(t, mm.steps_done() - steps0);
      return true;
    });
    prog.finish(m.time() - t0, steps);
    m.set_pre_force_hook({});
    record(m.time() - t0);
    snaps.write(m, x0, y0, m.u_ratio_by_id());
    sum.set("base_residual_disp_m", motion.disp.empty() ? 0.0 : motion.disp.back());
    sum.set("base_residual_vel_m_per_s", motion.vel.empty() ? 0.0 : motion.vel.back());
  }
  hist.flush();
  for (auto& e : exts) e->finish(b, dir, sum);
  crest_measure();
  sum.set("discs", static_cast<long>(m.size()));
  sum.set("contacts", static_cast<long>(m.contact_count(true)));
  if (std::isfinite(crest_max)) {
    sum.set("crest_settlement_m", crest_max);
    sum.set("crest_settlement_mean_m", crest_mean);
    sum.set("crest_dx_m", crest_dx);
    if (cs.has("outputs.H_m")) {
      sum.set("H_m", cs.num("outputs.H_m"));
      sum.set("crest_settlement_over_H", crest_max / cs.num("outputs.H_m"));
    }
  }
  sum.set("kinetic_energy_J_per_m", m.kinetic_energy());
  {
    const auto es = m.effective_stress_summary();
    if (es.contacts > 0) {
      const auto ur = m.u_ratio_by_id();
      double area = 0, a08 = 0, a095 = 0;
      for (size_t s = 0; s < m.size(); ++s) {
        if (m.material()[s] >= static_cast<int>(plan.materials.size()) ||
            plan.materials[m.material()[s]].law != "iwan_sand")
          continue;
        const double ai = M_PI * m.radius()[s] * m.radius()[s];
        const double u = ur[m.id(s)];
        area += ai;
        a08 += u >= 0.8 ? ai : 0;
        a095 += u >= 0.95 ? ai : 0;
      }
      sum.set("u_ratio_max", es.max_ratio);
      sum.set("u_ratio_mean", es.mean_ratio);
      sum.set("u_ratio_contact_max", es.max_contact_ratio);
      if (area > 0) {
        sum.set("ru_ge_0p8_area", a08 / area);
        sum.set("liquefied_ge_0p95", a095 / area);
      }
      sum.set("iwan_stack_drops", static_cast<long>(es.drops));
    }
  }
  sum.set("wall_time_s", wall.seconds());
  sum.set("threads", threads);
  sum.set("peak_rss_bytes", static_cast<long>(peak_rss_bytes()));
  if (opt.on_summary) opt.on_summary(sum);
  write_file_atomic(dir / "summary.json", sum.dump());
  log::info("results in {}  ({:.1f} s wall, {} discs, {} thread(s))", dir.string(), wall.seconds(), m.size(), threads);
  log::close_file();
  return 0;
}

}  // namespace ryudo::coupling
