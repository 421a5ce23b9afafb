// Naka-gawa countermeasure cases: the geometry holds the sections.md §4 areas, two full cases check
// with `ryudo info` (more than 8 000 discs), and the reduced (a) existing and (c) DMM + pile cases run
// end to end (pack, settle, 0.5 s of shaking) with the pile stress check in summary.json — the steel
// pipe pile's (SKY400/SKY490) and the sheet pile's (a beam pile, SY295), each under its name — and a
// `ryudo compare` table over both.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "beam/steel.hpp"
#include "io/case.hpp"
#include "io/geometry.hpp"
#include "../test_util.hpp"

using namespace ryudo;

namespace {
bool has_key(const std::string& json, const std::string& k) { return json.find("\"" + k + "\"") != std::string::npos; }
}  // namespace

TEST_CASE("Naka-gawa geometry: sections.md §4 areas, every piece of the four models") {
  const auto g = io::load_geometry(test::source("cases/nakagawa_common/geometry.geo"));
  double total = 0;
  for (const auto& r : g.regions) total += r.area();
  CHECK(total == Approx(2770.0).epsilon(1e-9));  // sections.md §4.3 total
  CHECK(g.regions.size() == 22);
  // Table 7 zones (sections.md §4.4-4.5)
  CHECK(g.region("DMM_L3")->area() == Approx(36.8));
  CHECK(g.region("DMM_L4")->area() == Approx(30.4));
  CHECK(g.region("DMM_L5")->area() == Approx(30.4));
  CHECK(g.region("LAND_L2")->area() == Approx(12.8));
  CHECK(g.region("LAND_L3")->area() == Approx(59.2));
  // the embankment above the water table (Emb-A) and the sheet pile from A.P. 0.0 to A.P. -10.0
  CHECK(g.region("L1_embA")->area() == Approx(102.08));
  REQUIRE(g.curves.count("sheet_pile"));
  double ymin = 1e9, ymax = -1e9;
  for (const auto& c : g.curves.at("sheet_pile"))
    for (auto p : c) ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  CHECK(ymax - ymin == Approx(10.0));
}

TEST_CASE("Naka-gawa full cases are valid and hold more than 8 000 discs") {
  // the simplest and the fullest of the eight (all are written by the same make_cases.py)
  for (const char* mf : {"existing/case.toml", "dmm_pile_landside/case_kobe.toml"}) {
      const auto c = test::source(std::string("cases/nakagawa_") + mf).string();
      auto r = test::run_ryudo("info " + c);
      INFO(c << "\n" << r.output);
      REQUIRE(r.rc == 0);
      const auto i = r.output.find("discs ≈ ");
      REQUIRE(i != std::string::npos);
      CHECK(std::stol(r.output.substr(i + std::string("discs ≈ ").size())) > 8000);
    }
}

TEST_CASE("reduced Naka-gawa (a) and (c) end to end: settlement/H, Table 4 class, pile stress check, compare") {
  const auto a = test::source("cases/nakagawa_common/reduced_existing.toml").string();
  const auto c = test::source("cases/nakagawa_common/reduced_dmm_pile.toml").string();
  auto ra = test::run_ryudo("run " + a + " --threads 1 --out naka_t");
  INFO(ra.output);
  REQUIRE(ra.rc == 0);
  auto rc = test::run_ryudo("run " + c + " --threads 1 --out naka_t");
  INFO(rc.output);
  REQUIRE(rc.rc == 0);
  const auto sa = test::slurp("naka_t/nakagawa_existing_reduced/summary.json");
  const auto sc = test::slurp("naka_t/nakagawa_dmm_pile_reduced/summary.json");
  for (const auto* s : {&sa, &sc}) {
    CHECK(test::json_key(*s, "H_m") == 7.0);
    CHECK(std::isfinite(test::json_key(*s, "crest_settlement_over_H")));
    CHECK(has_key(*s, "table4_fs_du_class"));
  }
  // (a): the existing sheet pile is a beam pile (make_cases.py; the rigid wall is --sheet-pile rigid): its own
  // steel check against SY295 under its name, and it is pile 0 (the only one)
  CHECK(sa.find("\"pile_names\": \"sheet\"") != std::string::npos);
  const double sa_sig = test::json_key(sa, "piles.sheet.sigma_max_Pa");
  CHECK(sa_sig > 0);
  // σ_max by hand from the section the case gives the sheet pile and the N, M the run reports at that instant and
  // depth: σ = |N|/A + |M|/Z (beam/steel's combined stress); the pile_* key of pile 0 is the same figure
  {
    const auto cs = io::CaseFile::load(a);
    const double A = cs.num("piles.sheet.A_m2_per_m"), Z = cs.num("piles.sheet.Z_m3_per_m");
    const double hand = std::fabs(test::json_key(sa, "piles.sheet.sigma_max_N_N_per_m")) / A +
                        std::fabs(test::json_key(sa, "piles.sheet.sigma_max_M_Nm_per_m")) / Z;
    CHECK(sa_sig == Approx(hand).epsilon(1e-6));
    CHECK(test::json_key(sa, "pile_sigma_max_Pa") == Approx(hand).epsilon(1e-6));
  }
  CHECK(test::json_key(sa, "piles.sheet.utilisation.SY295_seismic") ==
        Approx(sa_sig / beam::allowable_stress(beam::Grade::SY295, beam::LoadCase::Seismic)).epsilon(1e-9));
  CHECK(test::json_key(sa, "piles.sheet.utilisation_normal") ==
        Approx(sa_sig / 180e6).epsilon(1e-9));
  CHECK(test::json_key(sa, "piles.sheet.top_dx_max_m") >= std::fabs(test::json_key(sa, "piles.sheet.top_dx_m")));
  CHECK_FALSE(has_key(sa, "piles.pipe.index"));
  // (c): the steel check of the pipe pile over time and depth, against the allowables of beam/steel
  const double sig = test::json_key(sc, "pile_sigma_max_Pa");
  CHECK(sig > 0);
  CHECK(test::json_key(sc, "utilisation.SKY400_seismic") ==
        Approx(sig / beam::allowable_stress(beam::Grade::SKY400, beam::LoadCase::Seismic)).epsilon(1e-9));
  CHECK(test::json_key(sc, "utilisation.SKY490_normal") ==
        Approx(sig / beam::allowable_stress(beam::Grade::SKY490, beam::LoadCase::Normal)).epsilon(1e-9));
  CHECK(test::json_key(sc, "pile_stress_samples") >= 40);  // every 0.01 s of the 0.5 s shake
  const auto st = test::slurp("naka_t/nakagawa_dmm_pile_reduced/pile_0_stress.csv");
  CHECK(st.rfind("time_s,sigma_max_Pa,depth_m", 0) == 0);
  CHECK(std::count(st.begin(), st.end(), '\n') >= 41);
  CHECK(test::json_key(sc, "pile_top_dx_max_m") >= std::fabs(test::json_key(sc, "pile_top_dx_m")));
  // (c) holds two piles: pile 0 the pipe pile (the pile_* keys), pile 1 the sheet pile; every per-pile output
  // is written for both, the summary names them
  CHECK(sc.find("\"pile_names\": \"pipe,sheet\"") != std::string::npos);
  CHECK(test::json_key(sc, "piles.pipe.index") == 0);
  CHECK(test::json_key(sc, "piles.sheet.index") == 1);
  // the steel check by hand: sigma = |N|/A + |M|/Z over the nodes of every profile in pile_0.csv, with the
  // case's own A_m2_per_m = 0.0579 and Z_m3_per_m = 0.01138, equals pile_0_stress.csv's row at that time and
  // never exceeds the summary's maximum over time
  {
    std::string hdr;
    const auto prof = test::csv_rows(test::slurp("naka_t/nakagawa_dmm_pile_reduced/pile_0.csv"), &hdr);
    REQUIRE(hdr.rfind("time_s,depth_m,w_m,theta_rad,N_N_per_m,M_Nm_per_m", 0) == 0);
    std::map<double, double> by_time;
    for (const auto& r : prof) {
      const double s_hand = std::fabs(r[4]) / 0.0579 + std::fabs(r[5]) / 0.01138;
      by_time[r[0]] = std::max(by_time[r[0]], s_hand);
    }
    const auto rows = test::csv_rows(st);
    int matched = 0;
    double hand_max = 0;
    for (const auto& [t, s_hand] : by_time) {
      hand_max = std::max(hand_max, s_hand);
      for (const auto& r : rows)
        if (std::fabs(r[0] - t) < 1e-6) {
          CHECK(s_hand == Approx(r[1]).epsilon(1e-6));
          ++matched;
        }
    }
    std::printf("Naka-gawa (c) pipe pile: sigma by hand at %d profile times (of %zu), max %.6g Pa; summary max %.6g Pa\n",
                matched, by_time.size(), hand_max, sig);
    CHECK(matched >= 2);
    CHECK(hand_max <= sig * (1 + 1e-9));
  }
  CHECK(test::json_key(sc, "piles.pipe.utilisation.SKY400_seismic") == test::json_key(sc, "utilisation.SKY400_seismic"));
  const double sc_sheet = test::json_key(sc, "piles.sheet.sigma_max_Pa");
  CHECK(sc_sheet > 0);
  CHECK(sc_sheet != sig);
  CHECK(test::json_key(sc, "piles.sheet.utilisation_seismic") ==
        Approx(sc_sheet / beam::allowable_stress(beam::Grade::SY295, beam::LoadCase::Seismic)).epsilon(1e-9));
  for (const char* f : {"pile_0.csv", "pile_0_py.csv", "pile_0_stress.csv", "pile_1.csv", "pile_1_py.csv", "pile_1_stress.csv"})
    CHECK(std::filesystem::file_size(std::string("naka_t/nakagawa_dmm_pile_reduced/") + f) > 100);
  const auto st1 = test::slurp("naka_t/nakagawa_dmm_pile_reduced/pile_1_stress.csv");
  CHECK(std::count(st1.begin(), st1.end(), '\n') >= 41);
  // the SY295 sheet pile's file has its own grade's utilisations too; the SKY400 pipe pile's does not
  CHECK(st.find("util_SY295") == std::string::npos);
  const auto h1 = st1.substr(0, st1.find('\n'));
  const std::string own = ",head_dx_m,util_SY295_normal,util_SY295_seismic";
  REQUIRE(h1.size() > own.size());
  CHECK(h1.substr(h1.size() - own.size()) == own);
  {
    // last row: sigma_max / 180 N/mm2 and / 270 N/mm2
    const auto rows = test::csv_rows(st1);
    REQUIRE(!rows.empty());
    const auto& v = rows.back();
    REQUIRE(v.size() == 12);
    CHECK(v[10] == Approx(v[1] / beam::allowable_stress(beam::Grade::SY295, beam::LoadCase::Normal)).epsilon(1e-5));
    CHECK(v[11] == Approx(v[1] / beam::allowable_stress(beam::Grade::SY295, beam::LoadCase::Seismic)).epsilon(1e-5));
  }
  // ryudo compare: one row per run, the table and the figure written
  auto rcmp = test::run_ryudo("compare naka_t/nakagawa_existing_reduced naka_t/nakagawa_dmm_pile_reduced -o naka_t/cmp");
  INFO(rcmp.output);
  REQUIRE(rcmp.rc == 0);
  const auto md = test::slurp("naka_t/cmp.md");
  CHECK(md.find("| nakagawa_existing_reduced |") != std::string::npos);
  CHECK(md.find("| nakagawa_dmm_pile_reduced |") != std::string::npos);
  CHECK(md.find("max σ sheet pile (MPa)") != std::string::npos);
  {
    // the sheet pile's σ_max of (a) in MPa, one decimal, is in the table
    char buf[32];
    std::snprintf(buf, sizeof buf, "| %.1f |", sa_sig / 1e6);
    CHECK(md.find(buf) != std::string::npos);
  }
  CHECK(std::filesystem::file_size("naka_t/cmp.png") > 1000);
  // a folder that is not a run folder
  auto bad = test::run_ryudo("compare naka_t");
  CHECK(bad.rc == 2);
  CHECK(bad.output.find("summary.json") != std::string::npos);
}
