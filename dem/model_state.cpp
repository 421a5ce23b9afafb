// Model state serialization (checkpoints): every member of Model and Model::Impl that decides the
// future trajectory, so that N steps straight and N/2 steps, write_state, read_state into a fresh
// Model, N/2 steps give bit-identical results.
//
// What is written (slot order, as stored): the disc arrays including the forces of the last
// evaluation (the next kick uses them) and the positions at the last list build (they decide when
// the next rebuild happens); ids and slot map, flags, follow groups; walls with their current end
// points, group velocities and displacements (total and since the last rebuild); gravity, damping,
// skin, dt (user, factor, resolved), overlap limit, time, steps, rebuilds, boundary work; the law
// definitions, the material-pair table and each group's parameter table; every contact group's
// candidate lists with their coefficients, states, forces and F_b0, and the states carried across
// rebuilds; the shaking flag and the per-disc u ratios of the last list build; the dirty flags.
// Not written, rebuilt identically: the cell grid (rebuilt at each list build), the parallel
// gather's CSR (built by step() when missing), the packed disc copies (refreshed by every step()).
// Not written, the caller's: the thread count, quiet flag and hooks of the model read into.
#include <fmt/format.h>

#include <cstring>
#include <limits>
#include <string>
#include <type_traits>

#include "core/error.hpp"
#include "dem/model.hpp"
#include "dem/model_impl.hpp"

namespace ryudo::dem {

namespace {

// 2: contact::PoreState::Ev_ref (the effective-stress states 8 B longer); 3: the closed form's states hold 4 turning
// points inline (contact::ClosedStatePooled), the rest follow each list's states; carried states are not kept
constexpr std::uint32_t kStateVersion = 3;
constexpr char kMagic[8] = {'R', 'Y', 'D', 'E', 'M', 'S', 'T', 'A'};

// Records are written as their bytes with the padding bits cleared: a struct's padding (e.g. after
// the enums and bools of the law parameters) holds whatever the stack or heap held there, so without
// this two runs of one binary write different checkpoints of the same state.
template <class T>
constexpr bool kMayHavePadding = std::is_class_v<T> || std::is_union_v<T> || std::is_same_v<T, long double>;

class Out {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    if constexpr (kMayHavePadding<T>) {
      T c = v;
      clear_padding(c);
      b_.append(reinterpret_cast<const char*>(&c), sizeof(T));
    } else {
      b_.append(reinterpret_cast<const char*>(&v), sizeof(T));
    }
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    if (v.empty()) return;
    if constexpr (kMayHavePadding<T>) {
      b_.reserve(b_.size() + v.size() * sizeof(T));
      for (const T& e : v) put(e);
    } else {
      b_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
  }
  void tag(const char* t) {  // section marker: a misaligned reader fails at the next tag
    put<std::uint32_t>(static_cast<std::uint32_t>(std::strlen(t)));
    b_.append(t);
  }
  std::string take() { return std::move(b_); }

 private:
  template <class T>
  static void clear_padding([[maybe_unused]] T& c) {
#if defined(__has_builtin)
#if __has_builtin(__builtin_clear_padding)
    __builtin_clear_padding(&c);  // GCC >= 11, Clang >= 16; without it the padding is written as found
#endif
#endif
  }
  std::string b_;
};

class In {
 public:
  In(const std::string& b, const std::string& ctx) : b_(b), ctx_(ctx) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T), "a value");
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> vec(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto n = get<std::uint64_t>();
    if (n > (b_.size() - pos_) / sizeof(T))
      fail(fmt::format("array '{}' claims {} entries, more than the data holds", what, n));
    std::vector<T> v(n);
    if (n) std::memcpy(static_cast<void*>(v.data()), b_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  void tag(const char* t) {
    const auto n = get<std::uint32_t>();
    need(n, t);
    if (n != std::strlen(t) || b_.compare(pos_, n, t) != 0) fail(fmt::format("section '{}' not where expected", t));
    pos_ += n;
  }
  bool done() const { return pos_ == b_.size(); }
  bool at_tag(const char* t) const {  // the next section is t (nothing consumed)
    const std::size_t n = std::strlen(t);
    if (b_.size() - pos_ < sizeof(std::uint32_t) + n) return false;
    std::uint32_t m;
    std::memcpy(&m, b_.data() + pos_, sizeof m);
    return m == n && b_.compare(pos_ + sizeof m, n, t) == 0;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(ctx_, "model state", "corrupt or incompatible DEM state: " + what,
                     "a DEM state written by this version of ryudo");
  }

 private:
  void need(std::size_t n, const char* what) const {
    if (n > b_.size() - pos_) fail(fmt::format("unexpected end of data reading {}", what));
  }
  const std::string& b_;
  std::string ctx_;
  std::size_t pos_ = 0;
};

void put_law(Out& o, const LawParams& p) {
  o.put<std::uint8_t>(static_cast<std::uint8_t>(p.index()));
  std::visit([&](const auto& v) { o.put(v); }, p);
}

template <std::size_t K = 0>
LawParams get_law_alt(In& in, std::size_t k) {
  if constexpr (K < std::variant_size_v<LawParams>) {
    if (k == K) return LawParams(std::in_place_index<K>, in.get<std::variant_alternative_t<K, LawParams>>());
    return get_law_alt<K + 1>(in, k);
  } else {
    in.fail(fmt::format("law kind {} is unknown", k));
  }
}

LawParams get_law(In& in) { return get_law_alt(in, in.get<std::uint8_t>()); }

// A list's contact states. Pooled closed-form states (contact::ClosedStatePooled) are written without their
// overflow block's address, then, state by state in list order, each stack's points past the inline ones
// (n − 4 points where n > 4): the points above n are not written (they are read by no step).
template <class S>
void put_states(Out& o, const std::vector<S>& v) {
  if constexpr (PooledState<S>) {
    constexpr int K = contact::kClosedInlinePoints;
    o.put<std::uint64_t>(v.size());
    for (const S& s : v) {
      S c = s;
      c.es.iwan.ovf = nullptr;
      o.put(c);
    }
    for (const S& s : v)
      for (int i = K; i < s.es.iwan.n; ++i) o.put(s.es.iwan.peek(i));
  } else {
    o.vec(v);
  }
}
// The carried states (empty outside a rebuild: Impl::sweep_overflow clears them), a pooled state's block address zeroed.
template <class Sv>
void put_saved(Out& o, const std::vector<Sv>& v) {
  if constexpr (PooledState<decltype(Sv::st)>) {
    o.put<std::uint64_t>(v.size());
    for (const Sv& s : v) {
      Sv c = s;
      c.st.es.iwan.ovf = nullptr;
      o.put(c);
    }
  } else {
    o.vec(v);
  }
}
template <class S>
std::vector<S> get_states(In& in, const char* what, OverflowPool& pool) {
  std::vector<S> v = in.vec<S>(what);
  if constexpr (PooledState<S>) {
    constexpr int K = contact::kClosedInlinePoints;
    for (S& s : v) {
      s.es.iwan.ovf = nullptr;
      if (s.es.iwan.n < 0 || s.es.iwan.n > contact::kClosedTurningPoints)
        in.fail(fmt::format("a contact's turning-point stack claims {} points", s.es.iwan.n));
    }
    for (S& s : v) {
      auto& iw = s.es.iwan;
      if (iw.n <= K) continue;
      pool.ensure(1);
      iw.ovf = pool.arena(0)->get();
      for (int i = K; i < iw.n; ++i) iw.ovf->p[i - K] = in.get<contact::TurningPoint>();
    }
  }
  return v;
}
template <class Sv>
std::vector<Sv> get_saved(In& in, const char* what) {
  std::vector<Sv> v = in.vec<Sv>(what);
  if constexpr (PooledState<decltype(Sv::st)>)
    for (Sv& s : v) s.st.es.iwan.ovf = nullptr;  // dead: the next rebuild writes the carried states again
  return v;
}

template <class G>
void put_group(Out& o, const G& g) {
  o.tag("group");
  o.vec(g.params);
  o.vec(g.pi); o.vec(g.pj); o.vec(g.coef); put_states(o, g.st); o.vec(g.fn); o.vec(g.ft); o.vec(g.fb0);
  o.vec(g.wi); o.vec(g.ww); o.vec(g.wcoef); put_states(o, g.wst); o.vec(g.wfn); o.vec(g.wft); o.vec(g.wfb0);
  put_saved(o, g.saved); put_saved(o, g.wsaved);
  // [rolling]
  o.put<std::uint8_t>(g.rolling);
  o.vec(g.rkr); o.vec(g.rcap); o.vec(g.mr); o.vec(g.wrkr); o.vec(g.wrcap); o.vec(g.wmr);
  // [/rolling]
}

template <class G>
void get_group(In& in, G& g, std::size_t ndisc, std::size_t nwall, OverflowPool& pool) {
  using Law = typename G::LawT;
  in.tag("group");
  g.params = in.vec<typename G::Params>("params");
  g.pi = in.vec<int>("pi"); g.pj = in.vec<int>("pj");
  g.coef = in.vec<typename G::Coef>("coef"); g.st = get_states<typename G::State>(in, "st", pool);
  g.fn = in.vec<double>("fn"); g.ft = in.vec<double>("ft"); g.fb0 = in.vec<double>("fb0");
  g.wi = in.vec<int>("wi"); g.ww = in.vec<int>("ww");
  g.wcoef = in.vec<typename G::Coef>("wcoef"); g.wst = get_states<typename G::State>(in, "wst", pool);
  g.wfn = in.vec<double>("wfn"); g.wft = in.vec<double>("wft"); g.wfb0 = in.vec<double>("wfb0");
  g.saved = get_saved<Saved<Law>>(in, "saved"); g.wsaved = get_saved<Saved<Law>>(in, "wsaved");
  // [rolling]
  g.rolling = in.get<std::uint8_t>() != 0;
  g.rkr = in.vec<double>("rkr"); g.rcap = in.vec<double>("rcap"); g.mr = in.vec<double>("mr");
  g.wrkr = in.vec<double>("wrkr"); g.wrcap = in.vec<double>("wrcap"); g.wmr = in.vec<double>("wmr");
  if (g.rkr.size() != g.rcap.size() || g.rkr.size() != g.mr.size() || g.wrkr.size() != g.wrcap.size() ||
      g.wrkr.size() != g.wmr.size())
    in.fail("a contact group's rolling arrays differ in length");
  if ((g.rolling || !g.rkr.empty()) && g.rkr.size() != g.pi.size()) in.fail("rolling arrays do not match the pairs");
  if ((g.rolling || !g.wrkr.empty()) && g.wrkr.size() != g.wi.size()) in.fail("rolling arrays do not match the wall contacts");
  // [/rolling]
  const std::size_t np = g.pi.size(), nw = g.wi.size();
  if (g.pj.size() != np || g.coef.size() != np || g.st.size() != np || g.fn.size() != np || g.ft.size() != np ||
      g.fb0.size() != np)
    in.fail("a contact group's pair arrays differ in length");
  if (g.ww.size() != nw || g.wcoef.size() != nw || g.wst.size() != nw || g.wfn.size() != nw || g.wft.size() != nw ||
      g.wfb0.size() != nw)
    in.fail("a contact group's wall arrays differ in length");
  for (std::size_t p = 0; p < np; ++p)
    if (g.pi[p] < 0 || g.pj[p] < 0 || static_cast<std::size_t>(g.pi[p]) >= ndisc ||
        static_cast<std::size_t>(g.pj[p]) >= ndisc)
      in.fail(fmt::format("pair {} names a disc slot outside [0, {})", p, ndisc));
  for (std::size_t p = 0; p < nw; ++p)
    if (g.wi[p] < 0 || static_cast<std::size_t>(g.wi[p]) >= ndisc || g.ww[p] < 0 ||
        static_cast<std::size_t>(g.ww[p]) >= nwall)
      in.fail(fmt::format("wall contact {} names a disc or wall outside the model", p));
  if constexpr (is_effective_stress<Law>::value) {
    for (const auto& c : g.coef)
      if (c.law < 0 || static_cast<std::size_t>(c.law) >= g.params.size()) in.fail("a contact names an unknown law");
    for (const auto& c : g.wcoef)
      if (c.law < 0 || static_cast<std::size_t>(c.law) >= g.params.size()) in.fail("a contact names an unknown law");
  }
  auto sorted = [](const auto& v) {
    for (std::size_t k = 1; k < v.size(); ++k)
      if (!(v[k - 1].key < v[k].key)) return false;
    return true;
  };
  if (!sorted(g.saved) || !sorted(g.wsaved)) in.fail("the carried contact states are not in key order");
  // Headroom (a quarter) in every list and in the carried states: read back, each holds exactly its
  // contents, so the next rebuild whose lists grow would reallocate and copy them (the 696-B states:
  // ~19 MB for the damaged section, 30-50 ms CPU in one rebuild, measured) and fault in the new
  // pages; a run that never stopped had grown them long before. Capacity only: no value changes.
  auto room = [](auto&... v) { (v.reserve(v.size() + v.size() / 4), ...); };
  room(g.pi, g.pj, g.coef, g.st, g.fn, g.ft, g.fb0, g.rkr, g.rcap, g.mr);
  room(g.wi, g.ww, g.wcoef, g.wst, g.wfn, g.wft, g.wfb0, g.wrkr, g.wrcap, g.wmr);
  room(g.saved, g.wsaved);
  // the carried states are empty between rebuilds (since version 3): room for the next rebuild's, which carries the
  // contacts with a history (save_scan's test), not every candidate: a quarter above the ones that have one now
  auto carried = [&](const auto& st, const auto& fb0, const auto& mr) {
    std::size_t c = 0;
    for (std::size_t p = 0; p < st.size(); ++p) c += st[p].active() || fb0[p] != 0.0 || (g.rolling && mr[p] != 0.0);
    return c;
  };
  const std::size_t cp = carried(g.st, g.fb0, g.mr), cw = carried(g.wst, g.wfb0, g.wmr);
  g.saved.reserve(cp + cp / 4);
  g.wsaved.reserve(cw + cw / 4);
}

template <class T>
void check_len(In& in, const std::vector<T>& v, std::size_t n, const char* what) {
  if (v.size() != n) in.fail(fmt::format("disc array '{}' has {} entries, not {}", what, v.size(), n));
}

}  // namespace

std::string Model::state_signature() {
  // Law kinds in registry order with the byte sizes of their parameter, coefficient and state
  // records: a build whose contact laws carry other state cannot read the checkpoint.
  std::string s = fmt::format("dem-state-{}", kStateVersion);
  Impl im;
  int k = 0;
  im.for_groups([&](const auto& g) {
    using G = std::decay_t<decltype(g)>;
    s += fmt::format(";{}:{}/{}/{}", law_name(static_cast<LawKind>(k++)), sizeof(typename G::Params),
                     sizeof(typename G::Coef), sizeof(typename G::State));
  });
  s += fmt::format(";kinds:{}", kLawKinds);
  return s;
}

std::string Model::write_state() const {
  const Impl& I = *impl_;
  Out o;
  for (char c : kMagic) o.put(c);
  o.put<std::uint32_t>(kStateVersion);
  const std::string sig = state_signature();
  o.put<std::uint32_t>(static_cast<std::uint32_t>(sig.size()));
  for (char c : sig) o.put(c);
  o.tag("discs");
  o.vec(x_); o.vec(y_); o.vec(vx_); o.vec(vy_); o.vec(w_); o.vec(r_); o.vec(m_); o.vec(invm_); o.vec(invI_);
  o.vec(fx_); o.vec(fy_); o.vec(tq_); o.vec(ux_); o.vec(uy_); o.vec(gscale_); o.vec(x0_); o.vec(y0_);
  o.vec(mat_); o.vec(region_); o.vec(id_); o.vec(follow_); o.vec(flags_);
  o.vec(slot_of_id_);
  o.tag("walls");
  o.vec(walls_); o.vec(wall_v_); o.vec(wall_disp_); o.vec(I.wall_disp_since);
  o.tag("scalars");
  o.put(gravity_); o.put(alpha_); o.put(skin_); o.put(dt_); o.put(user_dt_); o.put(fs_); o.put(overlap_limit_);
  o.put(time_); o.put(boundary_work_); o.put(steps_); o.put(rebuilds_);
  o.tag("laws");
  o.put<std::uint64_t>(I.laws.size());
  for (const auto& [k, p] : I.laws) {
    o.put<std::int32_t>(k.first);
    o.put<std::int32_t>(k.second);
    put_law(o, p);
  }
  o.put<std::uint8_t>(I.default_law.has_value());
  if (I.default_law) put_law(o, *I.default_law);
  o.put<std::int32_t>(I.nmat);
  o.vec(I.table);
  o.tag("contacts");
  I.for_groups([&](const auto& g) { put_group(o, g); });
  o.tag("effective_stress");
  o.put<std::uint8_t>(I.shaking);
  o.vec(I.disc_ru);
  // [rolling]
  o.tag("rolling");
  o.put<std::uint64_t>(I.rolling.size());
  for (const auto& [k, v] : I.rolling) {
    o.put<std::int32_t>(k.first);
    o.put<std::int32_t>(k.second);
    o.put(v);
  }
  o.put(I.default_rolling);
  o.vec(I.roll_table); o.vec(I.kt_table);
  o.tag("bonds");
  {
    const Bonds& B = I.bonds;
    o.vec(B.id_i); o.vec(B.id_j); o.vec(B.si); o.vec(B.sj); o.vec(B.kn); o.vec(B.ks); o.vec(B.km);
    o.vec(B.area); o.vec(B.inertia); o.vec(B.rb); o.vec(B.tensile); o.vec(B.shear); o.vec(B.fn); o.vec(B.fs);
    o.vec(B.mom); o.vec(B.e_break); o.vec(B.broken); o.vec(B.keys); o.vec(B.ofx); o.vec(B.ofy); o.vec(B.oti);
    o.vec(B.otj); o.vec(B.csr_begin); o.vec(B.csr);
  }
  o.tag("energy");
  o.put<std::uint8_t>(I.energy_on);
  o.put(I.e_slider); o.put(I.e_dashpot); o.put(I.e_rolling); o.put(I.e_damp);
  o.vec(I.eblk); o.vec(I.wblk); o.vec(I.dchunk);
  o.vec(uq_);
  // [/rolling]
  o.tag("gather");
  o.vec(I.csr_begin); o.vec(I.csr); o.vec(I.wcsr_begin); o.vec(I.wcsr);
  if (I.per_L > 0) {  // periodic in x (only then: a state without it reads as before)
    o.tag("periodic");
    o.put(I.per_x0); o.put(I.per_L);
    I.for_groups([&](const auto& g) { o.vec(g.psh); });
  }
  if (I.rolling_effective) o.tag("rolling_cap_effective");  // only then: a state without it reads as before
  if (I.rolling_iwan) o.tag("rolling_stiffness_iwan");      // likewise
  o.tag("flags");
  o.put<std::uint8_t>(I.laws_dirty); o.put<std::uint8_t>(I.list_dirty); o.put<std::uint8_t>(I.forces_valid);
  o.put<std::uint8_t>(I.dt_ready);
  o.tag("end");
  return o.take();
}

void Model::read_state(const std::string& bytes, const std::string& context) {
  In in(bytes, context);
  for (char c : kMagic)
    if (in.get<char>() != c) in.fail("no DEM state header");
  const auto ver = in.get<std::uint32_t>();
  if (ver != kStateVersion)
    throw InputError(context, "model state", fmt::format("DEM state version {} is not this program's", ver),
                     fmt::format("version {}", kStateVersion));
  {
    const auto n = in.get<std::uint32_t>();
    if (n > bytes.size()) in.fail("signature length");
    std::string sig;
    for (std::uint32_t k = 0; k < n; ++k) sig.push_back(in.get<char>());
    if (sig != state_signature())
      throw InputError(context, "model state",
                       fmt::format("the DEM state was written with another contact-law table ('{}')", sig),
                       fmt::format("'{}' (this program's)", state_signature()));
  }
  Model m;  // filled completely, then swapped in: a failed read leaves *this untouched
  Impl& I = *m.impl_;
  in.tag("discs");
  m.x_ = in.vec<double>("x"); m.y_ = in.vec<double>("y"); m.vx_ = in.vec<double>("vx"); m.vy_ = in.vec<double>("vy");
  m.w_ = in.vec<double>("omega"); m.r_ = in.vec<double>("r"); m.m_ = in.vec<double>("m");
  m.invm_ = in.vec<double>("invm"); m.invI_ = in.vec<double>("invI"); m.fx_ = in.vec<double>("fx");
  m.fy_ = in.vec<double>("fy"); m.tq_ = in.vec<double>("tq"); m.ux_ = in.vec<double>("ux");
  m.uy_ = in.vec<double>("uy"); m.gscale_ = in.vec<double>("gscale"); m.x0_ = in.vec<double>("x0");
  m.y0_ = in.vec<double>("y0"); m.mat_ = in.vec<int>("material"); m.region_ = in.vec<int>("region");
  m.id_ = in.vec<int>("id"); m.follow_ = in.vec<int>("follow"); m.flags_ = in.vec<std::uint8_t>("flags");
  m.slot_of_id_ = in.vec<std::size_t>("slot_of_id");
  const std::size_t n = m.x_.size();
  check_len(in, m.y_, n, "y"); check_len(in, m.vx_, n, "vx"); check_len(in, m.vy_, n, "vy");
  check_len(in, m.w_, n, "omega"); check_len(in, m.r_, n, "r"); check_len(in, m.m_, n, "m");
  check_len(in, m.invm_, n, "invm"); check_len(in, m.invI_, n, "invI"); check_len(in, m.fx_, n, "fx");
  check_len(in, m.fy_, n, "fy"); check_len(in, m.tq_, n, "tq"); check_len(in, m.ux_, n, "ux");
  check_len(in, m.uy_, n, "uy"); check_len(in, m.gscale_, n, "gscale"); check_len(in, m.x0_, n, "x0");
  check_len(in, m.y0_, n, "y0"); check_len(in, m.mat_, n, "material"); check_len(in, m.region_, n, "region");
  check_len(in, m.id_, n, "id"); check_len(in, m.follow_, n, "follow"); check_len(in, m.flags_, n, "flags");
  const std::size_t nid = m.slot_of_id_.size();
  if (nid < n) in.fail("fewer disc ids than discs");
  {
    std::size_t live = 0;
    for (std::size_t k = 0; k < nid; ++k) {
      const std::size_t s = m.slot_of_id_[k];
      if (s == std::numeric_limits<std::size_t>::max()) continue;
      if (s >= n || m.id_[s] != static_cast<int>(k)) in.fail(fmt::format("disc id {} maps to a wrong slot", k));
      ++live;
    }
    if (live != n) in.fail("the disc id map does not cover every disc");
  }
  for (std::size_t s = 0; s < n; ++s) {
    if (m.mat_[s] < 0 || m.mat_[s] > 4095) in.fail(fmt::format("slot {} has material {}", s, m.mat_[s]));
    if (!(m.r_[s] > 0) || !(m.m_[s] > 0)) in.fail(fmt::format("slot {} has radius {} m, mass {} kg/m", s, m.r_[s], m.m_[s]));
  }
  in.tag("walls");
  m.walls_ = in.vec<Wall>("walls"); m.wall_v_ = in.vec<Vec2>("wall_v"); m.wall_disp_ = in.vec<Vec2>("wall_disp");
  I.wall_disp_since = in.vec<Vec2>("wall_disp_since");
  const std::size_t ngroups = m.wall_v_.size();
  if (m.wall_disp_.size() != ngroups || I.wall_disp_since.size() != ngroups) in.fail("wall group arrays differ in length");
  for (const auto& w : m.walls_)
    if (w.group < 0 || static_cast<std::size_t>(w.group) >= ngroups || w.material < 0 || w.material > 4095)
      in.fail("a wall names an unknown group or material");
  for (int f : m.follow_)
    if (f < -1 || (f >= 0 && static_cast<std::size_t>(f) >= ngroups)) in.fail("a disc follows an unknown wall group");
  in.tag("scalars");
  m.gravity_ = in.get<Vec2>(); m.alpha_ = in.get<double>(); m.skin_ = in.get<double>(); m.dt_ = in.get<double>();
  m.user_dt_ = in.get<double>(); m.fs_ = in.get<double>(); m.overlap_limit_ = in.get<double>();
  m.time_ = in.get<double>(); m.boundary_work_ = in.get<double>(); m.steps_ = in.get<long>();
  m.rebuilds_ = in.get<long>();
  in.tag("laws");
  {
    const auto nl = in.get<std::uint64_t>();
    if (nl > bytes.size()) in.fail("law count");
    for (std::uint64_t k = 0; k < nl; ++k) {
      const int a = in.get<std::int32_t>(), b = in.get<std::int32_t>();
      if (a < 0 || b < a) in.fail("a law names a bad material pair");
      I.laws[{a, b}] = get_law(in);
    }
    if (in.get<std::uint8_t>()) I.default_law = get_law(in);
    I.nmat = in.get<std::int32_t>();
    I.table = in.vec<LawRef>("law table");
    if (I.nmat < 0 || I.nmat > 4096 || I.table.size() != static_cast<std::size_t>(I.nmat) * I.nmat)
      in.fail("the material-pair table does not match its size");
  }
  in.tag("contacts");
  I.for_groups([&](auto& g) { get_group(in, g, n, m.walls_.size(), I.ovf); });
  {
    std::size_t np[kLawKinds] = {};
    I.for_groups_indexed([&](int k, const auto& g) { np[k] = g.params.size(); });
    for (const auto& ref : I.table)
      if (ref.kind < -1 || ref.kind >= kLawKinds ||
          (ref.kind >= 0 && (ref.index < 0 || static_cast<std::size_t>(ref.index) >= np[ref.kind])))
        in.fail("the material-pair table names an unknown law");
  }
  in.tag("effective_stress");
  I.shaking = in.get<std::uint8_t>() != 0;
  I.disc_ru = in.vec<double>("disc_ru");
  if (I.shaking && I.disc_ru.size() != nid) in.fail("per-disc u ratios do not match the disc ids");
  // [rolling]
  in.tag("rolling");
  {
    const auto nr = in.get<std::uint64_t>();
    if (nr > bytes.size()) in.fail("rolling law count");
    for (std::uint64_t k = 0; k < nr; ++k) {
      const int a = in.get<std::int32_t>(), b = in.get<std::int32_t>();
      if (a < 0 || b < a) in.fail("a rolling friction names a bad material pair");
      I.rolling[{a, b}] = in.get<double>();
    }
    I.default_rolling = in.get<double>();
    I.roll_table = in.vec<double>("roll_table");
    I.kt_table = in.vec<double>("kt_table");
  }
  in.tag("bonds");
  {
    Bonds& B = I.bonds;
    B.id_i = in.vec<int>("bond id_i"); B.id_j = in.vec<int>("bond id_j"); B.si = in.vec<int>("bond si");
    B.sj = in.vec<int>("bond sj"); B.kn = in.vec<double>("bond kn"); B.ks = in.vec<double>("bond ks");
    B.km = in.vec<double>("bond km"); B.area = in.vec<double>("bond area"); B.inertia = in.vec<double>("bond inertia");
    B.rb = in.vec<double>("bond rb"); B.tensile = in.vec<double>("bond tensile"); B.shear = in.vec<double>("bond shear");
    B.fn = in.vec<double>("bond fn"); B.fs = in.vec<double>("bond fs"); B.mom = in.vec<double>("bond mom");
    B.e_break = in.vec<double>("bond e_break"); B.broken = in.vec<std::uint8_t>("bond broken");
    B.keys = in.vec<std::uint64_t>("bond keys"); B.ofx = in.vec<double>("bond ofx"); B.ofy = in.vec<double>("bond ofy");
    B.oti = in.vec<double>("bond oti"); B.otj = in.vec<double>("bond otj");
    B.csr_begin = in.vec<int>("bond csr_begin"); B.csr = in.vec<int>("bond csr");
    const std::size_t nb = B.id_i.size();
    for (const auto* v : {&B.kn, &B.ks, &B.km, &B.area, &B.inertia, &B.rb, &B.tensile, &B.shear, &B.fn, &B.fs, &B.mom,
                          &B.e_break, &B.ofx, &B.ofy, &B.oti, &B.otj})
      if (v->size() != nb) in.fail("bond arrays differ in length");
    if (B.id_j.size() != nb || B.si.size() != nb || B.sj.size() != nb || B.broken.size() != nb || B.keys.size() != nb)
      in.fail("bond arrays differ in length");
    for (std::size_t k = 0; k < nb; ++k)
      if (B.id_i[k] < 0 || B.id_j[k] < 0 || static_cast<std::size_t>(B.id_i[k]) >= nid ||
          static_cast<std::size_t>(B.id_j[k]) >= nid || B.si[k] < 0 || B.sj[k] < 0 ||
          static_cast<std::size_t>(B.si[k]) >= n || static_cast<std::size_t>(B.sj[k]) >= n)
        in.fail(fmt::format("bond {} names a disc outside the model", k));
    for (int c : B.csr)
      if (c < 0 || static_cast<std::size_t>(c >> 1) >= nb) in.fail("the bond gather names an unknown bond");
    if (!B.csr_begin.empty() && B.csr_begin.size() != n + 1) in.fail("the bond gather does not match the discs");
    for (int c : B.csr_begin)
      if (c < 0 || static_cast<std::size_t>(c) > B.csr.size()) in.fail("the bond gather is out of range");
  }
  in.tag("energy");
  I.energy_on = in.get<std::uint8_t>() != 0;
  I.e_slider = in.get<double>(); I.e_dashpot = in.get<double>(); I.e_rolling = in.get<double>();
  I.e_damp = in.get<double>();
  I.eblk = in.vec<double>("eblk"); I.wblk = in.vec<double>("wblk"); I.dchunk = in.vec<double>("dchunk");
  m.uq_ = in.vec<double>("uq");
  check_len(in, m.uq_, n, "uq");
  // [/rolling]
  in.tag("gather");
  I.csr_begin = in.vec<int>("csr_begin"); I.csr = in.vec<int>("csr");
  I.wcsr_begin = in.vec<int>("wcsr_begin"); I.wcsr = in.vec<int>("wcsr");
  {
    std::size_t npairs = 0, nwalls = 0;
    I.for_groups([&](const auto& g) { npairs += g.pi.size(); nwalls += g.wi.size(); });
    const bool ok = (I.csr_begin.empty() || I.csr_begin.size() == n + 1) &&
                    (I.wcsr_begin.empty() || I.wcsr_begin.size() == n + 1);
    if (!ok) in.fail("the parallel gather does not match the discs");
    for (int c : I.csr_begin)
      if (c < 0 || static_cast<std::size_t>(c) > I.csr.size()) in.fail("the parallel gather is out of range");
    for (int c : I.wcsr_begin)
      if (c < 0 || static_cast<std::size_t>(c) > I.wcsr.size()) in.fail("the parallel gather is out of range");
    for (int c : I.csr)
      if (c < 0 || static_cast<std::size_t>(c >> 1) >= npairs) in.fail("the parallel gather names an unknown pair");
    for (int c : I.wcsr)
      if (c < 0 || static_cast<std::size_t>(c) >= nwalls) in.fail("the parallel gather names an unknown wall contact");
  }
  if (in.at_tag("periodic")) {
    in.tag("periodic");
    I.per_x0 = in.get<double>(); I.per_L = in.get<double>();
    if (!(I.per_L > 0) || !std::isfinite(I.per_L) || !std::isfinite(I.per_x0)) in.fail("the periodic length is not > 0");
    I.for_groups([&](auto& g) {
      g.psh = in.vec<double>("psh");
      if (g.psh.size() != g.pi.size()) in.fail("the periodic shifts do not match the pairs");
    });
  }
  if (in.at_tag("rolling_cap_effective")) {
    in.tag("rolling_cap_effective");
    I.rolling_effective = true;
  }
  if (in.at_tag("rolling_stiffness_iwan")) {
    in.tag("rolling_stiffness_iwan");
    I.rolling_iwan = true;
  }
  in.tag("flags");
  I.laws_dirty = in.get<std::uint8_t>() != 0; I.list_dirty = in.get<std::uint8_t>() != 0;
  I.forces_valid = in.get<std::uint8_t>() != 0; I.dt_ready = in.get<std::uint8_t>() != 0;
  in.tag("end");
  if (!in.done()) in.fail("trailing bytes after the DEM state");
  if (!I.laws_dirty) {
    // the table is used as read: every material must have its row
    int nmat = 0;
    for (int mt : m.mat_) nmat = std::max(nmat, mt + 1);
    for (const auto& w : m.walls_) nmat = std::max(nmat, w.material + 1);
    if (nmat > I.nmat) in.fail("the material-pair table is smaller than the materials in use");
    // [rolling]
    if (I.roll_table.size() != I.table.size() || I.kt_table.size() != I.table.size())
      in.fail("the rolling-friction tables do not match the material-pair table");
    // [/rolling]
  }
  // scratch arrays of the pair pass, sized as at the last list build
  std::size_t npairs = 0, nwalls = 0;
  I.for_groups([&](const auto& g) { npairs += g.pi.size(); nwalls += g.wi.size(); });
  I.pfx.resize(npairs); I.pfy.resize(npairs); I.pti.resize(npairs); I.ptj.resize(npairs);
  I.wfx.resize(nwalls); I.wfy.resize(nwalls); I.wtq.resize(nwalls); I.wpow.resize(nwalls);
  // the caller's settings stay
  m.threads_ = threads_;
  m.parallel_min_discs_ = parallel_min_discs_;
  m.barrier_spin_s_ = barrier_spin_s_;
  m.quiet_ = quiet_;
  m.pre_force_ = std::move(pre_force_);
  m.post_step_ = std::move(post_step_);
  *this = std::move(m);
}

}  // namespace ryudo::dem
