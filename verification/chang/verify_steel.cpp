// ryudo verify steel: allowable and yield moments per metre of the Table 6 pipe pile for SKY400
// and SKY490 (theory.md §6), and the worked example M = 2.0 MN·m/m, N = 0.
#include <fmt/format.h>

#include "beam/section.hpp"
#include "beam/steel.hpp"
#include "verification/chang/reference.hpp"
#include "verification/report.hpp"

namespace ryudo::verification {
namespace {

using namespace ryudo::beam;

void ut(Report& r, const std::string& c, const std::string& q, double measured, const char* text) {
  const Printed p = printed(text);
  r.check(c, q, measured, p.value, p.rel_tol);
}

VerifyRegistrar reg("steel", "SKY400/SKY490 allowable moments for the Table 6 pile (JIS A 5530)", [](Report& r) {
  const Section s = table6_section();
  const std::string c = "steel/table6";
  ut(r, c, "Z = I/(D/2) [m3/m]", s.Z, "1.138e-2");
  struct M { Grade g; const char *normal, *seismic, *yield; };
  for (const M& m : {M{Grade::SKY400, "1.59320", "2.38980", "2.67430"}, M{Grade::SKY490, "2.10530", "3.15795", "3.58470"}}) {
    const std::string g = to_string(m.g);
    ut(r, c + " " + g, "allowable moment normal [MN m/m]", allowable_moment(m.g, LoadCase::Normal, s) / 1e6, m.normal);
    ut(r, c + " " + g, "allowable moment seismic [MN m/m]", allowable_moment(m.g, LoadCase::Seismic, s) / 1e6, m.seismic);
    ut(r, c + " " + g, "yield moment [MN m/m]", yield_moment(m.g, s) / 1e6, m.yield);
  }
  CheckOptions o280;
  o280.seismic_490_is_280 = true;
  ut(r, c + " SKY490 (280 N/mm2)", "allowable moment seismic [MN m/m]",
     allowable_moment(Grade::SKY490, LoadCase::Seismic, s, o280) / 1e6, "3.18640");
  // SKK grades (JIS A 5525) carry the same stresses as the SKY grades of the same strength
  r.check(c + " SKK400", "allowable moment seismic = SKY400", allowable_moment(Grade::SKK400, LoadCase::Seismic, s),
          allowable_moment(Grade::SKY400, LoadCase::Seismic, s), 1e-15);
  r.check(c + " SKK490", "allowable moment seismic = SKY490", allowable_moment(Grade::SKK490, LoadCase::Seismic, s),
          allowable_moment(Grade::SKY490, LoadCase::Seismic, s), 1e-15);
  // Example: M = 2.0 MN·m/m, N = 0
  const std::string e = "steel/table6 example M=2.0MNm/m";
  StressMax sm = max_stress({{0, 5, 0, 2.0e6}}, s);
  ut(r, e, "sigma [N/mm2]", sm.sigma / 1e6, "175.7469");
  const auto a = check(sm, Grade::SKY400, LoadCase::Seismic), b = check(sm, Grade::SKY400, LoadCase::Normal),
             d = check(sm, Grade::SKY490, LoadCase::Normal);
  r.check_true(e, "SKY400 seismic passes (sigma <= 210)", a.passes, a.sigma_max / 1e6, a.sigma_allow / 1e6);
  r.check_true(e, "SKY400 normal fails (sigma > 140)", !b.passes, b.sigma_max / 1e6, b.sigma_allow / 1e6);
  r.check_true(e, "SKY490 normal passes (sigma <= 185)", d.passes, d.sigma_max / 1e6, d.sigma_allow / 1e6);
});

}  // namespace
}  // namespace ryudo::verification
