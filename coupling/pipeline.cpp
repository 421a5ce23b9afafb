#include "coupling/pipeline.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/memory.hpp"
#include "core/timer.hpp"
#include "coupling/base_motion.hpp"
#include "coupling/extension.hpp"
#include "coupling/plan.hpp"
#include "coupling/run_lock.hpp"
#include "coupling/stages.hpp"
#include "dem/model.hpp"
#include "io/checkpoint.hpp"
#include "io/json.hpp"
#include "io/spec.hpp"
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
    // contacts() is a read (dem 359fed5): with forces out of date it evaluates them on a copy and leaves this
    // model, its slot order included, as it was; each contact carries the discs' ids, mapped to slots below
    const auto contacts = m.contacts();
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
    for (const auto& c : contacts) {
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
    entries_.emplace_back(m.time(), rel);
  }
  // checkpoint state
  void save(io::ByteWriter& w) const {
    w.put<std::int32_t>(count_);
    w.put<double>(solid_fraction_);
    w.put<std::uint64_t>(entries_.size());
    for (const auto& [t, f] : entries_) {
      w.put<double>(t);
      w.put_string(f);
    }
  }
  void load(io::ByteReader& r) {
    count_ = r.get<std::int32_t>();
    solid_fraction_ = r.get<double>();
    const auto n = r.get<std::uint64_t>();
    if (n > 10000000 || count_ < 0) r.fail("snapshot count");
    entries_.clear();
    pvd_ = io::PvdSeries(dir_ / "particles.pvd");
    for (std::uint64_t k = 0; k < n; ++k) {
      const double t = r.get<double>();
      const std::string f = r.get_string();
      entries_.emplace_back(t, f);
    }
  }
  // a new series (a branched run), keeping the porosity
  void restart() {
    count_ = 0;
    entries_.clear();
  }
  // rewrites the PVD from the entries (resume) and removes snapshots written after the checkpoint
  void restore_files() {
    for (const auto& [t, f] : entries_) pvd_.add(t, f);
    if (entries_.empty()) std::filesystem::remove(dir_ / "particles.pvd");
    for (auto& e : std::filesystem::directory_iterator(dir_ / "vtu")) {
      const std::string fn = e.path().filename().string();
      int k = -1;
      if (std::sscanf(fn.c_str(), "particles_%d.vtu", &k) == 1 && k >= count_) std::filesystem::remove(e.path());
    }
  }

 private:
  std::filesystem::path dir_;
  io::PvdSeries pvd_;
  int count_ = 0;
  double solid_fraction_;
  std::vector<std::pair<double, std::string>> entries_;
};

const char* kHistoryHeader =
    "time_s,stage,kinetic_energy_J_per_m,unbalanced_ratio,contacts,base_disp_x_m,base_vel_x_m_per_s,"
    "base_acc_x_m_per_s2,crest_settlement_max_m,crest_settlement_mean_m,crest_dx_m,u_ratio_max,u_ratio_mean\n";

// history.csv, kept in memory and rewritten atomically at each flush.
class History {
 public:
  explicit History(std::filesystem::path p) : path_(std::move(p)), text_(kHistoryHeader) {}
  void row(const std::string& line) { text_ += line + "\n"; }
  void flush() { write_file_atomic(path_, text_); }
  std::string& text() { return text_; }

 private:
  std::filesystem::path path_;
  std::string text_;
};

std::string opt_num(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : ""; }

// ---- run state carried by checkpoints ---------------------------------------------------------
enum Stage : std::int32_t { kStart = 0, kPacked = 1, kSettled = 2, kShaking = 3, kShaken = 4 };
const char* stage_name(std::int32_t s) {
  switch (s) {
    case kPacked: return "pack";
    case kSettled: return "settle";
    case kShaking: return "shake (in progress)";
    case kShaken: return "shake";
    default: return "start";
  }
}

struct Cursor {
  std::int32_t stage = kStart;
  std::vector<double> x0, y0;  // reference positions by id (displacements, crest)
  std::vector<int> crest_ids;
  // shake
  double t0 = 0, duration = 0, next_h = 0, next_v = 0, next_cp = 0;
  long steps0 = 0;
  std::uint32_t motion_crc = 0;
  // instability bookkeeping (shake)
  double e0 = 0, bw0 = 0, w_fixed = 0, floor = 0;
  // checkpoints
  std::int32_t written = 0;
  std::vector<std::string> periodic;  // file names of the periodic checkpoints kept (oldest first)
  std::string branched_from;          // a branched run: the checkpoint it started from (kept through resumes)
};

void put_json(io::ByteWriter& w, const io::JsonObject& j) {
  w.put<std::uint64_t>(j.items().size());
  for (const auto& [k, v] : j.items()) {
    w.put_string(k);
    w.put<std::uint8_t>(static_cast<std::uint8_t>(v.index()));
    if (const double* d = std::get_if<double>(&v)) w.put(*d);
    else if (const long long* l = std::get_if<long long>(&v)) w.put(*l);
    else if (const bool* b = std::get_if<bool>(&v)) w.put<std::uint8_t>(*b);
    else if (const std::string* s = std::get_if<std::string>(&v)) w.put_string(*s);
  }
}

io::JsonObject get_json(io::ByteReader& r) {
  io::JsonObject j;
  const auto n = r.get<std::uint64_t>();
  if (n > 100000) r.fail("summary item count");
  for (std::uint64_t k = 0; k < n; ++k) {
    const std::string key = r.get_string();
    switch (r.get<std::uint8_t>()) {
      case 0: j.set(key, r.get<double>()); break;
      case 1: j.set(key, r.get<long long>()); break;
      case 2: j.set(key, r.get<std::uint8_t>() != 0); break;
      case 3: j.set(key, r.get_string()); break;
      case 4: j.set_null(key); break;
      default: r.fail("summary value type");
    }
  }
  return j;
}

void put_cursor(io::ByteWriter& w, const Cursor& c) {
  w.put(c.stage);
  w.put_vector(c.x0); w.put_vector(c.y0); w.put_vector(c.crest_ids);
  w.put(c.t0); w.put(c.duration); w.put(c.next_h); w.put(c.next_v); w.put(c.next_cp); w.put(c.steps0);
  w.put(c.motion_crc);
  w.put(c.e0); w.put(c.bw0); w.put(c.w_fixed); w.put(c.floor);
  w.put(c.written);
  w.put<std::uint64_t>(c.periodic.size());
  for (const auto& p : c.periodic) w.put_string(p);
  w.put_string(c.branched_from);
}

Cursor get_cursor(io::ByteReader& r) {
  Cursor c;
  c.stage = r.get<std::int32_t>();
  if (c.stage < kStart || c.stage > kShaken) r.fail("stage");
  c.x0 = r.get_vector<double>(); c.y0 = r.get_vector<double>(); c.crest_ids = r.get_vector<int>();
  if (c.x0.size() != c.y0.size()) r.fail("reference positions");
  c.t0 = r.get<double>(); c.duration = r.get<double>(); c.next_h = r.get<double>(); c.next_v = r.get<double>();
  c.next_cp = r.get<double>(); c.steps0 = r.get<long>();
  c.motion_crc = r.get<std::uint32_t>();
  c.e0 = r.get<double>(); c.bw0 = r.get<double>(); c.w_fixed = r.get<double>(); c.floor = r.get<double>();
  c.written = r.get<std::int32_t>();
  const auto n = r.get<std::uint64_t>();
  if (n > 16) r.fail("periodic checkpoint list");
  for (std::uint64_t k = 0; k < n; ++k) c.periodic.push_back(r.get_string());
  c.branched_from = r.get_string();
  return c;
}

// ---- the run's inputs carried by checkpoints (section "inputs") --------------------------------
void put_polylines(io::ByteWriter& w, const std::vector<io::Polyline>& v) {
  w.put<std::uint64_t>(v.size());
  for (const auto& p : v) w.put_vector(p);
}

std::vector<io::Polyline> get_polylines(io::ByteReader& r) {
  const auto n = r.get<std::uint64_t>();
  if (n > r.left()) r.fail("polyline count");
  std::vector<io::Polyline> v(n);
  for (auto& p : v) p = r.get_vector<Vec2>();
  return v;
}

void put_inputs(io::ByteWriter& w, const RunInputs& in) {
  w.put<std::uint8_t>(in.geometry ? 1 : 0);
  if (in.geometry) {
    const io::Geometry& g = *in.geometry;
    w.put_string(in.geometry_digest);
    w.put_string(g.file.string());
    w.put<std::uint64_t>(g.regions.size());
    for (const auto& rg : g.regions) {
      w.put_string(rg.name);
      put_polylines(w, rg.loops);
    }
    w.put<std::uint64_t>(g.curves.size());
    for (const auto& [name, c] : g.curves) {
      w.put_string(name);
      put_polylines(w, c);
    }
    w.put(g.lo);
    w.put(g.hi);
  }
  w.put<std::uint8_t>(in.motion ? 1 : 0);
  if (in.motion) {
    const BaseMotion& m = *in.motion;
    w.put_string(in.motion_digest);
    w.put(m.dt);
    w.put_vector(m.acc); w.put_vector(m.vel); w.put_vector(m.disp);
    w.put_string(m.description); w.put_string(m.provenance_json); w.put_string(m.file);
    w.put(m.window_start_s); w.put(m.scale); w.put<std::int32_t>(m.polarity); w.put<std::uint8_t>(m.stand_in);
  }
}

RunInputs get_inputs(io::ByteReader& r) {
  RunInputs in;
  if (r.get<std::uint8_t>()) {
    io::Geometry g;
    in.geometry_digest = r.get_string();
    g.file = r.get_string();
    const auto nr = r.get<std::uint64_t>();
    if (nr > r.left()) r.fail("region count");
    for (std::uint64_t k = 0; k < nr; ++k) {
      io::Region rg;
      rg.name = r.get_string();
      rg.loops = get_polylines(r);
      g.regions.push_back(std::move(rg));
    }
    const auto nc = r.get<std::uint64_t>();
    if (nc > r.left()) r.fail("curve count");
    for (std::uint64_t k = 0; k < nc; ++k) {
      std::string name = r.get_string();
      g.curves[name] = get_polylines(r);
    }
    g.lo = r.get<Vec2>();
    g.hi = r.get<Vec2>();
    in.geometry = std::move(g);
  }
  if (r.get<std::uint8_t>()) {
    BaseMotion m;
    in.motion_digest = r.get_string();
    m.dt = r.get<double>();
    m.acc = r.get_vector<double>(); m.vel = r.get_vector<double>(); m.disp = r.get_vector<double>();
    if (m.vel.size() != m.acc.size() || m.disp.size() != m.acc.size()) r.fail("base motion lengths");
    m.description = r.get_string(); m.provenance_json = r.get_string(); m.file = r.get_string();
    m.window_start_s = r.get<double>(); m.scale = r.get<double>(); m.polarity = r.get<std::int32_t>();
    m.stand_in = r.get<std::uint8_t>() != 0;
    in.motion = std::move(m);
  }
  return in;
}

// A checkpoint as read back.
struct Loaded {
  std::filesystem::path path;
  std::string case_path, case_text;
  std::vector<std::string> overrides;
  std::string model;
  Cursor cur;
  io::JsonObject summary;
  std::string history;
  std::string snapshots;  // Snapshots::save bytes
  std::map<std::string, std::string> extensions;
  RunInputs inputs;
};

Loaded load_checkpoint(const std::filesystem::path& p) {
  const io::Checkpoint cp = io::read_checkpoint(p, dem::Model::state_signature());
  auto section = [&](const char* s) -> const std::string& {
    auto it = cp.sections.find(s);
    if (it == cp.sections.end())
      throw InputError(p.string(), "", fmt::format("the checkpoint has no '{}' section", s), "a run checkpoint of ryudo");
    return it->second;
  };
  if (cp.format < 2)
    throw InputError(p.string(), "", fmt::format("checkpoint format {}, written by an earlier ryudo: it does not carry the case's "
                                                 "geometry and motion, so this version cannot resume or branch from it", cp.format),
                     fmt::format("a checkpoint of format {} (run the case again with this version)", io::kCheckpointFormat));
  if (cp.program_version != kVersion)
    throw InputError(p.string(), "", fmt::format("the checkpoint was written by ryudo {}", cp.program_version),
                     fmt::format("a checkpoint of ryudo {} (this program)", kVersion));
  Loaded L;
  L.path = p;
  {
    io::ByteReader r(section("case"), p.string());
    L.case_path = r.get_string();
    L.case_text = r.get_string();
    const auto n = r.get<std::uint64_t>();
    if (n > 10000) r.fail("override count");
    for (std::uint64_t k = 0; k < n; ++k) L.overrides.push_back(r.get_string());
    if (!r.done()) r.fail("trailing bytes in 'case'");
  }
  L.model = section("model");
  {
    io::ByteReader r(section("inputs"), p.string());
    L.inputs = get_inputs(r);
    if (!r.done()) r.fail("trailing bytes in 'inputs'");
  }
  {
    io::ByteReader r(section("run"), p.string());
    L.cur = get_cursor(r);
    L.summary = get_json(r);
    L.history = r.get_string();
    L.snapshots = r.get_string();
    if (!r.done()) r.fail("trailing bytes in 'run'");
  }
  if (auto it = cp.sections.find("ground"); it != cp.sections.end()) {
    io::ByteReader r(it->second, p.string());
    RunInputs::File g;
    g.path = r.get_string();
    g.text = r.get_string();
    if (!r.done()) r.fail("trailing bytes in 'ground'");
    L.inputs.ground = std::move(g);
  }
  for (const auto& [k, v] : cp.sections)
    if (k.rfind("ext.", 0) == 0) L.extensions[k.substr(4)] = v;
  return L;
}

// The resolved case as dotted key = value lines (defaults filled in), for comparing two cases.
std::map<std::string, std::string> flatten(const io::CaseFile& cs) { return io::flatten_toml(cs.resolved_toml(), cs.path().string()); }

}  // namespace

bool branch_may_differ(const std::string& k) {
  for (const char* p : {"run.name", "run.threads", "run.parallel_min_discs", "motion.", "stages.shake.", "stages.load.", "outputs.", "piles",
                        "modifiers"})
    if (k.rfind(p, 0) == 0) return true;
  return false;
}

namespace {

enum class Mode { fresh, resume, branch };

// resolved.toml's last lines with a ground file: the values the calibration put in place of the case's
// (the table above is the case's), so the file says what the materials ran with
std::string ground_comment(const Plan& p) {
  if (!p.ground.file) return "";
  const io::GroundFile& g = *p.ground.file;
  std::string s = fmt::format("\n# ground: {} (sha256 {}) replaces these values of the table above:\n", g.file, g.sha256);
  for (size_t k = 0; k < p.materials.size() && k < p.ground.materials.size(); ++k) {
    const io::MaterialGround& mg = p.ground.materials[k];
    if (mg.entry < 0) {
      s += fmt::format("#   {}: none (not calibrated: {})\n", p.materials[k].spec.where, mg.reason);
      continue;
    }
    for (const auto& v : g.entries[mg.entry].set)
      if (p.cs->overridden(p.materials[k].spec.where + "." + v.key).empty())  // a --set's value is in the table
        s += fmt::format("#   {}.{} = {} ({}.set.{})\n", p.materials[k].spec.where, v.key, v.value, g.entries[mg.entry].where, v.key);
    if (!mg.calibrated) s += fmt::format("#   {}: not calibrated: {}\n", p.materials[k].spec.where, mg.reason);
  }
  return s;
}

// ---- recorders ------------------------------------------------------------------------------------

// The crest: the discs that start within outputs.crest and in its top 2R (chosen once the structures
// are installed, carried by the cursor), and their settlement and drift since then.
struct Crest {
  double max = NAN, mean = NAN, dx = NAN;
  static std::vector<int> select(const io::CaseFile& cs, const io::OutputsSpec& out, dem::Model& m) {
    std::vector<int> ids;
    if (!out.crest) return ids;
    const double w[2] = {out.crest->first, out.crest->second};  // [x_min, x_max], x_min < x_max (io::read_run_specs)
    double top = -1e300, rmax = 0;
    for (size_t s = 0; s < m.size(); ++s)
      if (m.x()[s] >= w[0] && m.x()[s] <= w[1]) {
        top = std::max(top, m.y()[s] + m.radius()[s]);
        rmax = std::max(rmax, m.radius()[s]);
      }
    for (size_t s = 0; s < m.size(); ++s)
      if (m.x()[s] >= w[0] && m.x()[s] <= w[1] && m.y()[s] + m.radius()[s] >= top - 2 * rmax) ids.push_back(m.id(s));
    if (ids.empty()) cs.fail("outputs.crest", "no disc lies in the crest window", "a window over the crest");
    return ids;
  }
  void measure(dem::Model& m, const Cursor& cur) {
    if (cur.crest_ids.empty()) return;
    double mx = -1e300, sum_s = 0, sum_dx = 0;
    for (int id : cur.crest_ids) {
      const size_t s = m.slot(id);
      const double settle = cur.y0[id] - m.y()[s];
      mx = std::max(mx, settle);
      sum_s += settle;
      sum_dx += m.x()[s] - cur.x0[id];
    }
    max = mx;
    mean = sum_s / cur.crest_ids.size();
    dx = sum_dx / cur.crest_ids.size();
  }
};

// The instability checks of the shake (decisions.md H): discs leaving the domain; kinetic energy of
// the free discs above 10 x (energy at the start + boundary work + work of prescribed discs + released
// potential energy); non-finite state and excessive overlap are the model's. Its bookkeeping (e0, bw0,
// w_fixed, floor) lives in the cursor, so a resumed shake checks against the same budget.
class InstabilityCheck {
 public:
  InstabilityCheck(dem::Model& m, const Plan& plan, Cursor& cur, bool started) : cur_(cur), g_(m.gravity()) {
    for (size_t s = 0; s < m.size(); ++s)
      if (m.flags()[s] & dem::kFixed) fixed_ids_.push_back(m.id(s));
    std::sort(fixed_ids_.begin(), fixed_ids_.end());
    if (!started) {
      double ke, pe;
      free_energy(m, ke, pe);
      double el = 0, wsum = 0;
      for (const auto& c : m.contacts()) el += 0.5 * std::max(0.0, c.fn) * c.overlap;
      for (size_t s = 0; s < m.size(); ++s)
        if (!(m.flags()[s] & dem::kFixed)) wsum += m.mass()[s] * norm(g_) * m.radius()[s];
      cur.e0 = ke + el;
      cur.bw0 = m.boundary_work();
      cur.w_fixed = 0;
      cur.floor = 1e-6 * wsum;
    }
    lo_ = plan.geometry.lo;
    hi_ = plan.geometry.hi;
    span_ = std::max(hi_.x - lo_.x, hi_.y - lo_.y);
  }
  // after each step: the work of the prescribed (fixed) discs
  void step(dem::Model& mm, double dt) {
    for (int id : fixed_ids_) {
      const size_t s = mm.slot(id);
      const double ms = mm.mass()[s] * mm.gravity_scale()[s];
      cur_.w_fixed -= ((mm.unbalanced_fx()[s] - ms * g_.x) * mm.vx()[s] + (mm.unbalanced_fy()[s] - ms * g_.y) * mm.vy()[s]) * dt;
    }
  }
  void check(dem::Model& m, double t) const {
    for (size_t s = 0; s < m.size(); ++s) {
      const double x = m.x()[s], y = m.y()[s];
      if (x < lo_.x - 0.5 * span_ || x > hi_.x + 0.5 * span_ || y < lo_.y - 0.5 * span_ || y > hi_.y + span_)
        throw UnstableError(fmt::format(
            "shake: step {}, t = {:.6g} s: disc {} left the domain: at ({:.6g}, {:.6g}) m, velocity ({:.4g}, {:.4g}) "
            "m/s; the model spans [{:.4g}, {:.4g}] x [{:.4g}, {:.4g}] m; dt = {:.4g} s, dt/dt_crit = {:.3f}",
            m.steps_done(), t, m.id(s), x, y, m.vx()[s], m.vy()[s], lo_.x, hi_.x, lo_.y, hi_.y, m.dt(),
            m.dt() / m.critical_dt()));
    }
    double ke, pe;
    free_energy(m, ke, pe);
    const double avail = cur_.e0 + (m.boundary_work() - cur_.bw0) + cur_.w_fixed + pe;
    if (ke > 10.0 * std::max(avail, 0.0) + cur_.floor) {
      size_t worst = 0;
      double vmax = -1;
      for (size_t s = 0; s < m.size(); ++s) {
        const double v = std::hypot(m.vx()[s], m.vy()[s]);
        if (!(m.flags()[s] & dem::kFixed) && v > vmax) { vmax = v; worst = s; }
      }
      throw UnstableError(fmt::format(
          "shake: step {}, t = {:.6g} s: kinetic energy {:.4g} J/m exceeds 10 x the energy put in ({:.4g} J/m: "
          "start {:.4g}, walls {:.4g}, prescribed discs {:.4g}, gravity {:.4g}); fastest disc {} at ({:.6g}, {:.6g}) m, "
          "{:.4g} m/s; dt = {:.4g} s, dt/dt_crit = {:.3f}",
          m.steps_done(), t, ke, avail, cur_.e0, m.boundary_work() - cur_.bw0, cur_.w_fixed, pe, m.id(worst),
          m.x()[worst], m.y()[worst], vmax, m.dt(), m.dt() / m.critical_dt()));
    }
  }

 private:
  void free_energy(dem::Model& m, double& ke, double& pe_released) const {
    ke = 0;
    pe_released = 0;
    for (size_t s = 0; s < m.size(); ++s) {
      if (m.flags()[s] & dem::kFixed) continue;
      const double ms = m.mass()[s];
      ke += 0.5 * ms * (m.vx()[s] * m.vx()[s] + m.vy()[s] * m.vy()[s]) +
            0.25 * ms * m.radius()[s] * m.radius()[s] * m.omega()[s] * m.omega()[s];
      const int id = m.id(s);
      pe_released -= ms * m.gravity_scale()[s] * (g_.x * (cur_.x0[id] - m.x()[s]) + g_.y * (cur_.y0[id] - m.y()[s]));
    }
  }
  Cursor& cur_;
  std::vector<int> fixed_ids_;
  Vec2 g_, lo_, hi_;
  double span_ = 0;
};

// A periodic output of the shake: due every `interval` s of shaking from `next` (kept in the cursor).
struct Due {
  double& next;
  double interval;
  bool operator()(double t) const { return t + 1e-12 >= next; }
  void advance() { next += interval; }
};

// ---- the run: a list of stages over one model ---------------------------------------------------------

// A run: the plan, its folder (locked), the model, the recorders (history, snapshots, crest,
// extensions' own) and the cursor. run() goes through the stages in order; each runs while the cursor
// is before its end and is passed over (its `skip`) otherwise, so a resume or a branch is the same
// list started at the cursor of its checkpoint.
class RunLoop {
 public:
  RunLoop(const io::CaseFile& cs, const RunOptions& opt, const Loaded* from, Mode mode, const RunInputs* carried)
      : cs_(cs), opt_(opt), from_(from), mode_(mode), plan_(make_plan(cs, carried)),
        dir_(mode == Mode::resume ? from->path.parent_path() : opt.out_root / cs.name()),
        snaps_(dir_, plan_.materials.front().porosity), hist_(dir_ / "history.csv") {
    // the extensions (piles, improved ground) check their input when they are made: before the folder is touched
    exts_ = make_extensions(plan_);
    open_folder();
  }
  int threads() const { return threads_; }
  const Plan& plan() const { return plan_; }
  int run(Built& b);

 private:
  struct Stage {
    const char* name;
    std::int32_t end;            // the cursor's stage once it has run
    void (RunLoop::*run)();
    void (RunLoop::*skip)();     // when the cursor is already past it (resume, branch)
  };
  void open_folder();
  void restore();
  void report_dt();
  void log_dt();
  void stage_pack();
  void stage_settle();
  void settle_skipped();
  void stage_install();
  void restore_extensions();
  void stage_shake();
  void shake_begin(const BaseMotion& motion, double duration, int rough_base_discs);
  void record(double t, const BaseMotion& motion);
  void finish();
  void liquefied_area();
  void write_summary();
  void record_ground();
  void checkpoint(const std::string& file);
  UnstableError unstable(const Error& e);
  void nothing() {}

  Stopwatch wall_;
  const io::CaseFile& cs_;
  const RunOptions& opt_;
  const Loaded* from_;
  Mode mode_;
  Plan plan_;
  std::filesystem::path dir_;
  std::optional<FolderLock> lock_;
  int threads_ = 0;
  Built* b_ = nullptr;
  dem::Model* m_ = nullptr;
  Snapshots snaps_;
  History hist_;
  io::JsonObject sum_;
  Cursor cur_;
  std::vector<std::unique_ptr<RunExtension>> exts_;
  std::string last_checkpoint_;
  Crest crest_;
};

void RunLoop::open_folder() {
  std::filesystem::create_directories(dir_);
  lock_.emplace(dir_, mode_ == Mode::resume ? "resume" : "run");  // refused (2) while another run holds it
  std::filesystem::create_directories(dir_ / "vtu");
  if (mode_ != Mode::resume) {
    for (auto& e : std::filesystem::directory_iterator(dir_ / "vtu")) std::filesystem::remove(e.path());
    for (auto& e : std::filesystem::directory_iterator(dir_))
      if (e.path().filename().string().rfind("checkpoint_", 0) == 0 && e.path() != opt_.from)
        std::filesystem::remove(e.path());
    for (const char* f : {"run.log", "summary.json", "history.csv", "particles.pvd", "report.md"})
      std::filesystem::remove(dir_ / f);
    // what an earlier run or its report left (pile profiles, figures) would pass for this run's
    std::filesystem::remove_all(dir_ / "png");
    for (auto& e : std::filesystem::directory_iterator(dir_))
      if (e.is_regular_file() && e.path().filename().string().rfind("pile_", 0) == 0) std::filesystem::remove(e.path());
  } else {
    std::filesystem::remove(dir_ / "summary.json");  // a finished run's summary is written again at the end
  }
  log::open_file(dir_ / "run.log");
  write_file_atomic(dir_ / "resolved.toml", cs_.resolved_toml() + ground_comment(plan_));
  threads_ = opt_.threads > 0 ? opt_.threads : static_cast<int>(plan_.specs.run.threads);
  if (threads_ <= 0) threads_ = omp_get_max_threads();
  log::info("ryudo {} — case {} ({}), {} thread(s)", kVersion, cs_.name(), cs_.path().string(), threads_);
  for (const auto& o : cs_.overrides()) log::info("override: --set {}", o);
}

// The state of the checkpoint a resume or a branch starts from.
void RunLoop::restore() {
  if (!from_) return;
  dem::Model& m = *m_;
  m.read_state(from_->model, from_->path.string());
  cur_ = from_->cur;
  io::ByteReader sr(from_->snapshots, from_->path.string());
  snaps_.load(sr);
  if (mode_ == Mode::resume) {
    sum_ = from_->summary;
    hist_.text() = from_->history;
    snaps_.restore_files();
    log::info("resumed from {} (stage {}, t = {:.6g} s, step {})", from_->path.string(), stage_name(cur_.stage), m.time(),
              m.steps_done());
    return;
  }
  // branch: the settled state of the other run; its pack/settle results, a fresh output series
  for (const auto& [k, v] : from_->summary.items())
    if (k == "porosity_achieved" || k.rfind("settle_", 0) == 0 || k == "K0") {
      if (const double* d = std::get_if<double>(&v)) sum_.set(k, *d);
    }
  std::istringstream hs(from_->history);
  std::string line;
  std::getline(hs, line);
  while (std::getline(hs, line))
    if (line.find(",settle,") != std::string::npos) hist_.row(line);
  snaps_.restart();
  cur_.written = 0;
  cur_.periodic.clear();
  cur_.branched_from = from_->path.string();
  log::info("branched from {} (settled at t = {:.6g} s, step {})", from_->path.string(), m.time(), m.steps_done());
}

int RunLoop::run(Built& b) {
  b_ = &b;
  m_ = &b.model;
  log::info("{}", plan_.summary());
  restore();
  sum_.set("version", kVersion);
  sum_.set("case", cs_.name());
  sum_.set("schema", 1);
  record_ground();
  static const Stage kStages[] = {
      {"pack", kPacked, &RunLoop::stage_pack, &RunLoop::nothing},
      {"time step", kShaking, &RunLoop::report_dt, &RunLoop::log_dt},  // resumed past install: the run's own figures
      {"settle", kSettled, &RunLoop::stage_settle, &RunLoop::settle_skipped},
      {"install", kShaking, &RunLoop::stage_install, &RunLoop::restore_extensions},
      {"shake", kShaken, &RunLoop::stage_shake, &RunLoop::nothing},
  };
  try {
    for (const Stage& s : kStages) (this->*(cur_.stage < s.end ? s.run : s.skip))();
    finish();
  } catch (const Error& e) {
    if (e.code() != ExitCode::unstable) throw;
    throw unstable(e);
  }
  write_summary();
  return 0;
}

// What the materials stand on (coupling::GroundPlan): summary.json's ground_file, ground_file_sha256 and
// ground_calibrated.<material>; run.log names every material without a calibration for its radius.
void RunLoop::record_ground() {
  const GroundPlan& g = plan_.ground;
  if (g.file) {
    sum_.set("ground_file", g.file->file);
    sum_.set("ground_file_sha256", g.file->sha256);
  } else {
    sum_.set_null("ground_file");
  }
  std::string names;
  for (size_t k = 0; k < plan_.materials.size(); ++k) {
    const bool cal = k < g.materials.size() && g.materials[k].calibrated;
    sum_.set("ground_calibrated." + plan_.materials[k].name, cal);
    if (!cal) names += (names.empty() ? "" : ", ") + plan_.materials[k].name;
  }
  if (names.empty()) log::info("ground: every material runs on its calibration ({})", g.file->file);
  else if (g.file) log::warn("ground: not calibrated for the radius it runs at: {} (see the ground lines above)", names);
  else log::info("ground: no calibration file (ground.file): every material is uncalibrated ({})", names);
}

// A checkpoint: case, inputs, model, run cursor, summary, history, snapshots, extension states.
void RunLoop::checkpoint(const std::string& file) {
  dem::Model& m = *m_;
  io::Checkpoint cp;
  cp.program_version = kVersion;
  cp.law_table = dem::Model::state_signature();
  {
    io::ByteWriter w;
    w.put_string(cs_.path().string());
    w.put_string(cs_.text());  // the text the run started with, never the file as it is now
    w.put<std::uint64_t>(cs_.overrides().size());
    for (const auto& o : cs_.overrides()) w.put_string(o);
    cp.sections["case"] = w.bytes();
  }
  cp.sections["model"] = m.write_state();
  {
    io::ByteWriter w;
    put_inputs(w, plan_.inputs);
    cp.sections["inputs"] = w.bytes();
  }
  if (plan_.inputs.ground) {  // only with a ground file: a case without one writes the checkpoint it always wrote
    io::ByteWriter w;
    w.put_string(plan_.inputs.ground->path);
    w.put_string(plan_.inputs.ground->text);
    cp.sections["ground"] = w.bytes();
  }
  ++cur_.written;
  {
    io::ByteWriter w;
    put_cursor(w, cur_);
    put_json(w, sum_);
    w.put_string(hist_.text());
    io::ByteWriter sw;
    snaps_.save(sw);
    w.put_string(sw.bytes());
    cp.sections["run"] = w.bytes();
  }
  for (const auto& e : exts_) {
    std::string st;
    if (!e->save_state(*b_, st)) {
      log::warn("checkpoint {} not written: the {} extension cannot save its state yet", file, e->name());
      --cur_.written;
      return;
    }
    cp.sections[std::string("ext.") + e->name()] = st;
  }
  io::write_checkpoint(dir_ / file, cp);
  last_checkpoint_ = (dir_ / file).string();
  log::info("checkpoint: {} (stage {}, t = {:.6g} s, step {})", last_checkpoint_, stage_name(cur_.stage), m.time(),
            m.steps_done());
}

UnstableError RunLoop::unstable(const Error& e) {
  hist_.flush();
  const std::string cp = last_checkpoint_.empty() ? (from_ ? from_->path.string() : std::string()) : last_checkpoint_;
  return UnstableError(std::string(e.what()) + (cp.empty() ? "; no checkpoint written yet"
                                                           : "; last good checkpoint: " + cp + " (ryudo resume " + cp + ")"));
}

void RunLoop::stage_pack() {
  if (plan_.specs.stages.pack.enabled) {
    PackReport pr = pack_stage(*b_, plan_);
    snaps_.set_porosity(pr.porosity);
    sum_.set("porosity_achieved", pr.porosity);
    snaps_.write(*m_, {}, {}, {});
  }
  cur_.stage = kPacked;
  checkpoint("checkpoint_pack.bin");
}

void RunLoop::report_dt() {
  dem::Model& m = *m_;
  sum_.set("dt_s", m.dt());
  sum_.set("dt_crit_s", m.critical_dt());
  sum_.set("dt_over_dt_crit", m.dt() / m.critical_dt());
  log_dt();
}

void RunLoop::log_dt() {
  dem::Model& m = *m_;
  log::info("dt = {:.4g} s, dt_crit = {:.4g} s, dt/dt_crit = {:.3f}", m.dt(), m.critical_dt(), m.dt() / m.critical_dt());
}

void RunLoop::stage_settle() {
  dem::Model& m = *m_;
  if (plan_.specs.stages.settle.enabled) {
    SettleReport sr = settle_stage(*b_, plan_);
    sum_.set("settle_unbalanced_ratio", sr.ratio);
    sum_.set("settle_time_s", sr.time);
    sum_.set("K0", sr.K0);
    if (sr.iwan_ratio >= 0) {
      sum_.set("iwan_equilibrium_unbalanced_ratio", sr.iwan_ratio);
      sum_.set("iwan_equilibrium_time_s", sr.iwan_time);
    }
    // the settled state's ratio: the Iwan hold's when it ran (the last stage of the settle), else the static settle's
    hist_.row(fmt::format("{:.6f},settle,{:.6g},{:.6g},{},0,0,0,,,,0,0", m.time(), m.kinetic_energy(),
                          sr.iwan_ratio >= 0 ? sr.iwan_ratio : sr.ratio, m.contact_count(true)));
    snaps_.write(m, {}, {}, {});
  }
  cur_.stage = kSettled;
  checkpoint("checkpoint_settle.bin");
}

// A branch starts its own snapshot series from the settled state, with the shake's damping.
void RunLoop::settle_skipped() {
  if (mode_ != Mode::branch) return;
  m_->set_local_damping(plan_.specs.stages.shake.local_damping);
  snaps_.write(*m_, {}, {}, {});
}

// Structures beside the soil (piles) installed on the settled ground, their load stage, then the
// reference positions (displacements, by stable id) and the crest discs.
void RunLoop::stage_install() {
  dem::Model& m = *m_;
  const double dt_before_install = m.dt();
  for (auto& e : exts_) {
    log::info("install: {}", e->name());
    e->install(*b_, plan_);
  }
  if (!exts_.empty()) {  // install may lower dt (pile trench fill discs, bonds): dt_s is the one used from here on
    sum_.set("dt_before_install_s", dt_before_install);
    sum_.set("dt_s", m.dt());
    sum_.set("dt_crit_s", m.critical_dt());
    sum_.set("dt_over_dt_crit", m.dt() / m.critical_dt());
    log::info("after install: dt = {:.4g} s (was {:.4g} s), dt/dt_crit = {:.3f}", m.dt(), dt_before_install,
              m.dt() / m.critical_dt());
  }
  if (plan_.specs.stages.load.enabled)
    for (auto& e : exts_) e->load_stage(*b_, plan_, dir_);
  int max_id = -1;
  for (size_t s = 0; s < m.size(); ++s) max_id = std::max(max_id, m.id(s));
  cur_.x0.assign(max_id + 1, 0.0);
  cur_.y0.assign(max_id + 1, 0.0);
  for (size_t s = 0; s < m.size(); ++s) {
    cur_.x0[m.id(s)] = m.x()[s];
    cur_.y0[m.id(s)] = m.y()[s];
  }
  cur_.crest_ids = Crest::select(cs_, plan_.specs.outputs, m);
}

void RunLoop::restore_extensions() {
  for (auto& e : exts_) {
    auto it = from_->extensions.find(e->name());
    if (it == from_->extensions.end() || !e->load_state(*b_, plan_, it->second))
      throw InputError(from_->path.string(), "", fmt::format("the checkpoint holds no state of the {} extension", e->name()),
                       "a checkpoint written by a run of this case");
  }
}

// history.csv: one row of the shake
void RunLoop::record(double t, const BaseMotion& motion) {
  dem::Model& m = *m_;
  crest_.measure(m, cur_);
  const auto es = m.effective_stress_summary();
  hist_.row(fmt::format("{:.6f},shake,{:.6g},{:.6g},{},{:.9g},{:.9g},{:.9g},{},{},{},{:.6g},{:.6g}", t, m.kinetic_energy(),
                        m.unbalanced_ratio(), m.contact_count(true), motion.disp_at(t), motion.vel_at(t),
                        motion.acc_at(t), opt_num(crest_.max), opt_num(crest_.mean), opt_num(crest_.dx), es.max_ratio,
                        es.mean_ratio));
}

// The start of the shake (not on a resume into it): the motion's figures, the output times. The
// rough base is fixed before (stage_shake), so the motion is sampled at the shake's own step.
void RunLoop::shake_begin(const BaseMotion& motion, double duration, int rough_base_discs) {
  dem::Model& m = *m_;
  sum_.set("shake_duration_s", duration);
  sum_.set("base_pga_m_per_s2", motion.pga());
  sum_.set("motion", motion.description);
  if (!motion.file.empty()) sum_.set("motion_file", motion.file);
  sum_.set("motion_window_start_s", motion.window_start_s);
  sum_.set("motion_scale", motion.scale);
  sum_.set("motion_polarity", motion.polarity);
  sum_.set("motion_stand_in", motion.stand_in);
  sum_.set("rough_base_discs", rough_base_discs);
  sum_.set("dt_shake_s", m.dt());  // the step used while shaking (after install and the rough base)
  cur_.t0 = m.time();
  cur_.next_h = 0;
  const double vint0 = plan_.specs.outputs.vtu_interval_s;
  cur_.next_v = vint0 > 0 ? vint0 : 1e300;
  const double cint0 = plan_.specs.outputs.checkpoint_interval_s;
  cur_.next_cp = cint0 > 0 ? cint0 : 1e300;
  cur_.steps0 = m.steps_done();
}

void RunLoop::stage_shake() {
  if (!plan_.specs.stages.shake.enabled) return;
  dem::Model& m = *m_;
  Built& b = *b_;
  const bool started = cur_.stage == kShaking;
  if (!started) {
    cur_.duration = plan_.shake_duration;
    if (opt_.t_end > 0) cur_.duration = std::min(cur_.duration, opt_.t_end);
  }
  const double duration = cur_.duration;
  // the rough base first: fixing its discs can change dt (the lightest free disc), and a sine motion is
  // sampled at dt, so a fresh run and a resume into the shake (whose model has the base fixed) build
  // the same motion
  const int rough_base_discs = started ? 0 : shake_setup(b, plan_).fixed_discs;
  BaseMotion motion = make_motion(plan_, duration, m.dt());
  const std::uint32_t mcrc = io::crc32(motion.vel.data(), motion.vel.size() * sizeof(double));
  if (started && mcrc != cur_.motion_crc)
    throw InputError(from_->path.string(), "motion", "the base motion rebuilt from the case differs from the one the run started with",
                     "the same motion file and motion keys as when the checkpoint was written");
  cur_.motion_crc = mcrc;
  log::info("motion: {}", motion.description);
  if (!started) shake_begin(motion, duration, rough_base_discs);
  const double t0 = cur_.t0;
  const io::OutputsSpec& out = plan_.specs.outputs;
  Due history{cur_.next_h, out.history_interval_s}, snapshot{cur_.next_v, out.vtu_interval_s},
      periodic{cur_.next_cp, out.checkpoint_interval_s};
  log::Progress prog("shake", duration);
  InstabilityCheck stability(m, plan_, cur_, started);
  m.set_pre_force_hook([&](dem::Model& mm) {
    const double t = mm.time() - t0;
    for (int gr : b.moving_groups) mm.set_wall_group_velocity(gr, {motion.vel_at(t), 0.0});
    for (auto& e : exts_) e->pre_force(b, t);
  });
  if (!started) {
    record(0, motion);
    cur_.stage = kShaking;
  }
  const double dt = m.dt();
  long ext_recorded_at = -1;  // the step of the extensions' last record (pile profiles with the snapshots)
  long steps = m.run_until(t0 + duration, [&](dem::Model& mm) {
    const double t = mm.time() - t0;
    for (auto& e : exts_) e->post_step(b, t);
    if (opt_.test_shake_hook) opt_.test_shake_hook(mm);
    stability.step(mm, dt);
    if ((mm.steps_done() - cur_.steps0) % 10 == 0) stability.check(mm, t);
    if (history(t)) {
      record(t, motion);
      history.advance();
    }
    if (snapshot(t)) {
      snaps_.write(mm, cur_.x0, cur_.y0, mm.u_ratio_by_id());
      for (auto& e : exts_) e->record(b, t, dir_);
      ext_recorded_at = mm.steps_done();
      hist_.flush();
      snapshot.advance();
    }
    if (periodic(t) && t < duration - 0.5 * dt) {
      periodic.advance();
      const std::string f = fmt::format("checkpoint_shake_{:05d}.bin", cur_.written);
      cur_.periodic.push_back(f);
      while (cur_.periodic.size() > 2) {
        std::filesystem::remove(dir_ / cur_.periodic.front());
        cur_.periodic.erase(cur_.periodic.begin());
      }
      checkpoint(f);
    }
    prog.update(t, mm.steps_done() - cur_.steps0);
    return true;
  });
  stability.check(m, m.time() - t0);
  prog.finish(m.time() - t0, steps);
  m.set_pre_force_hook({});
  record(m.time() - t0, motion);
  snaps_.write(m, cur_.x0, cur_.y0, m.u_ratio_by_id());
  // the extensions' state at the end of the shake (a pile's profile), as the history's and the snapshot's: run_until
  // stops up to half a step before t0 + duration, so the snapshot due at the end may not have fired inside the loop
  if (ext_recorded_at != m.steps_done())
    for (auto& e : exts_) e->record(b, m.time() - t0, dir_);
  sum_.set("base_residual_disp_m", motion.disp.empty() ? 0.0 : motion.disp.back());
  sum_.set("base_residual_vel_m_per_s", motion.vel.empty() ? 0.0 : motion.vel.back());
  cur_.stage = kShaken;
  checkpoint("checkpoint_shake.bin");
}

// The end of the stages: the recorders' last word (history, extensions, crest).
void RunLoop::finish() {
  dem::Model& m = *m_;
  hist_.flush();
  for (auto& e : exts_) e->finish(*b_, dir_, sum_);
  crest_.measure(m, cur_);
  sum_.set("discs", static_cast<long>(m.size()));
  sum_.set("contacts", static_cast<long>(m.contact_count(true)));
  if (std::isfinite(crest_.max)) {
    sum_.set("crest_settlement_m", crest_.max);
    sum_.set("crest_settlement_mean_m", crest_.mean);
    sum_.set("crest_dx_m", crest_.dx);
    if (const auto& H = plan_.specs.outputs.H_m) {
      sum_.set("H_m", *H);
      sum_.set("crest_settlement_over_H", crest_.max / *H);
    }
  }
}

// The pore-pressure figures of the effective-stress contacts and the share of iwan_sand area with
// U/σ_ini ≥ 0.8 and ≥ 0.95.
void RunLoop::liquefied_area() {
  dem::Model& m = *m_;
  const auto es = m.effective_stress_summary();
  if (es.contacts <= 0) return;
  const auto ur = m.u_ratio_by_id();
  double area = 0, a08 = 0, a095 = 0;
  for (size_t s = 0; s < m.size(); ++s) {
    if (m.material()[s] >= static_cast<int>(plan_.materials.size()) || plan_.materials[m.material()[s]].law != "iwan_sand")
      continue;
    const double ai = M_PI * m.radius()[s] * m.radius()[s];
    const double u = ur[m.id(s)];
    area += ai;
    a08 += u >= 0.8 ? ai : 0;
    a095 += u >= 0.95 ? ai : 0;
  }
  sum_.set("u_ratio_max", es.max_ratio);
  sum_.set("u_ratio_mean", es.mean_ratio);
  sum_.set("u_ratio_contact_max", es.max_contact_ratio);
  if (area > 0) {
    sum_.set("ru_ge_0p8_area", a08 / area);
    sum_.set("liquefied_ge_0p95", a095 / area);
  }
  sum_.set("iwan_stack_drops", static_cast<long>(es.drops));
}

// summary.json, through the one summary hook (RunOptions::on_summary) of run and resume alike.
void RunLoop::write_summary() {
  dem::Model& m = *m_;
  sum_.set("kinetic_energy_J_per_m", m.kinetic_energy());
  liquefied_area();
  if (mode_ == Mode::resume) sum_.set("resumed_from", from_->path.string());
  if (!cur_.branched_from.empty()) sum_.set("branched_from", cur_.branched_from);  // also when a branched run is resumed
  sum_.set("wall_time_s", wall_.seconds());
  {  // the DEM step's phases over this run's steps (dem::StepTimes), in run.log only: summary.json keys
     // would differ between a straight and a resumed run
    const dem::StepTimes& st = m.step_times();
    std::string by_law;
    for (int k = 0; k < dem::kLawKinds; ++k)
      if (st.pairs_by_law[k] > 0)
        by_law += fmt::format("{}{} {:.3g}", by_law.empty() ? "" : ", ", dem::law_name(static_cast<dem::LawKind>(k)), st.pairs_by_law[k]);
    std::string waits;
    for (std::size_t t = 0; t < st.wait_by_thread.size(); ++t) waits += fmt::format("{}{:.3g}", t ? " / " : "", st.wait_by_thread[t]);
    log::info("dem step phases ({} steps, s): pairs {:.3g} ({}), walls {:.3g}, bonds {:.3g}, rebuild {:.3g}, integrate {:.3g}, "
              "hooks {:.3g}, other {:.3g}{}", st.steps, st.pairs, by_law, st.walls, st.bonds, st.rebuild, st.integrate, st.hooks,
              st.other, waits.empty() ? std::string() : ", barrier waits by thread " + waits);
  }
  sum_.set("threads", threads_);
  sum_.set("threads_used", m.threads_used());  // 1 below run.parallel_min_discs
  sum_.set("peak_rss_bytes", static_cast<long>(peak_rss_bytes()));
  if (opt_.on_summary) opt_.on_summary(cs_, plan_.geometry, dir_, sum_);
  write_file_atomic(dir_ / "summary.json", sum_.dump());
  log::info("results in {}  ({:.1f} s wall, {} discs, {} thread(s){})", dir_.string(), wall_.seconds(), m.size(), threads_,
            m.threads_used() < threads_ ? fmt::format("; stepped on {}: fewer than run.parallel_min_discs = {} discs",
                                                      m.threads_used(), m.parallel_min_discs())
                                        : std::string());
  log::close_file();
}

int run_impl(const io::CaseFile& cs, const RunOptions& opt, const Loaded* from, Mode mode, const RunInputs* carried) {
  RunLoop loop(cs, opt, from, mode, carried);  // plan (bad input: exit 2 before the folder is touched), folder, lock
  Built b = build_model(loop.plan(), loop.threads());
  return loop.run(b);
}

}  // namespace

int run_case(const io::CaseFile& cs, const RunOptions& opt) {
  if (opt.from.empty()) return run_impl(cs, opt, nullptr, Mode::fresh, nullptr);
  const Loaded L = load_checkpoint(opt.from);
  if (std::filesystem::exists(opt.out_root / cs.name()) &&
      std::filesystem::equivalent(opt.from.parent_path(), opt.out_root / cs.name()))
    throw InputError(opt.from.string(), "", "the branched run would write into the folder of the run it starts from",
                     "another run.name (--set run.name=...) or --out for the branched run");
  if (L.cur.stage != kSettled)
    throw InputError(opt.from.string(), "", fmt::format("the checkpoint is at the end of stage '{}'", stage_name(L.cur.stage)),
                     "a checkpoint at the end of settling (checkpoint_settle.bin) to branch from");
  const io::CaseFile other = io::CaseFile::parse(L.case_text, L.case_path, L.overrides, true);
  const auto a = flatten(other), b = flatten(cs);
  std::vector<std::string> diff;
  for (const auto& [k, v] : a)
    if (!branch_may_differ(k) && (!b.count(k) || b.at(k) != v)) diff.push_back(k + " (" + v + " there)");
  for (const auto& [k, v] : b)
    if (!branch_may_differ(k) && !a.count(k)) diff.push_back(k + " (absent there)");
  if (!diff.empty()) {
    std::string list;
    for (size_t k = 0; k < diff.size() && k < 8; ++k) list += (k ? ", " : "") + diff[k];
    if (diff.size() > 8) list += fmt::format(" and {} more", diff.size() - 8);
    throw InputError(cs.path().string(), "",
                     fmt::format("the case differs from the one settled in {} in keys that decide the settled state: {}",
                                 opt.from.string(), list),
                     "the same geometry, materials, packing and settling (only run.name, run.threads, run.parallel_min_discs, motion, "
                     "stages.shake/load, outputs, piles and modifiers may change)");
  }
  // the settled state stands on the geometry the other run read: use that one, and refuse a
  // geometry file changed since (the keys above are equal, the file's contents may not be)
  RunInputs carried;
  if (L.inputs.geometry) {
    carried.geometry = L.inputs.geometry;
    carried.geometry_digest = L.inputs.geometry_digest;
    const std::filesystem::path gf = cs.file("geometry.file");
    if (io::digest(read_file(gf)) != L.inputs.geometry_digest)
      throw InputError(gf.string(), "", fmt::format("the geometry file differs from the one the run in {} was settled on",
                                                    opt.from.parent_path().string()),
                       "the same geometry file contents (the settled state stands on them)");
  }
  // the settled state stands on the calibration the other run applied: the same (ground.file is a key
  // that must be equal, above), and its bytes unchanged since
  if (L.inputs.ground) {
    carried.ground = L.inputs.ground;
    const auto now = io::read_case_ground(cs);  // read as the run reads it: a folder, a FIFO or a missing file named
    if (now && now->text != L.inputs.ground->text)
      cs.fail("ground.file",
              fmt::format("the ground-calibration file {} differs from the one the run in {} was settled on", now->file,
                          opt.from.parent_path().string()),
              "the same calibration file contents (the settled state stands on them)");
  }
  return run_impl(cs, opt, &L, Mode::branch, &carried);
}

int resume_run(const std::filesystem::path& checkpoint, const RunOptions& opt) {
  const Loaded L = load_checkpoint(checkpoint);
  // the case as the run read it, with its geometry and motion from the checkpoint: no file is opened
  const io::CaseFile cs = io::CaseFile::parse(L.case_text, L.case_path, L.overrides, true);
  if (io::read_run_specs(cs).ground_file && !L.inputs.ground)
    throw InputError(checkpoint.string(), "", "the checkpoint does not carry the case's ground-calibration file (ground.file)",
                     "a checkpoint written by this version of ryudo");
  RunOptions o = opt;
  o.t_end = -1;
  return run_impl(cs, o, &L, Mode::resume, &L.inputs);
}

}  // namespace ryudo::coupling
