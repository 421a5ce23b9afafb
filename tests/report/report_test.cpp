// `ryudo report OUT_DIR`: (1) on a synthetic run folder whose answers are known by construction (crest
// settlement maximum and 2 m centre mean, toe and crest dx, U/σ_ini area fractions), (2) end to end on the
// output of a tiny box run, (3) the exit code 2 for a folder that is not a run folder.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "io/vtu.hpp"
#include "tests/test_util.hpp"

namespace fs = std::filesystem;
using ryudo::test::run_ryudo;

namespace {

// The value in the "Derived" table of report.md for a row whose first cell is `name`.
double derived_value(const std::string& md, const std::string& name) {
  const std::regex re("\\| " + std::regex_replace(name, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
                      R"( \| ([-+0-9.eE]+|nan|inf) \|)");
  std::smatch m;
  if (!std::regex_search(md, m, re)) return NAN;
  return std::stod(m[1].str());
}

bool is_png(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  return f.gcount() == 8 && static_cast<unsigned char>(sig[0]) == 0x89 && std::string(sig + 1, 3) == "PNG";
}

const std::vector<std::string> kFigures = {"deformed_u_ratio.png", "displacement.png",  "crest_settlement.png",
                                           "horizontal_displacement.png",
                                           "base_motion.png",      "base_spectrum.png", "u_ratio_history.png"};

// Keys of a flat JSON object (the summary.json `ryudo run` writes).
std::vector<std::string> json_keys(const std::string& text) {
  std::vector<std::string> keys;
  const std::regex re(R"re("([A-Za-z0-9_.]+)"\s*:)re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it)
    keys.push_back((*it)[1].str());
  return keys;
}

struct Disc {
  double x0, y0, dx, dy, u;
  int mat;
};

// Sand: a grid of r = 0.1 m discs over x ∈ [0, 10] m, top y = 2 m, except a river channel x < 1.6 m with
// its top at 0.8 m, and one column at the right wall with its top at 0.8 m; embankment (material 0) on x ∈ [2, 8] m, y ∈ [2, 3] m. Water table y = 2 m.
// Settlement 0.5 m for x0 ∈ [4, 6] m, 0.2 m elsewhere; dx = +0.3 m everywhere; U/σ_ini = 1 for the sand
// below y = 1 m under x ∈ [2.4, 7.6] m (half of the wet rows there), 0 elsewhere.
std::vector<Disc> synthetic_discs() {
  std::vector<Disc> d;
  const double r = 0.1;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 15; ++j) {
      const double x = r + 2 * r * i, y = r + 2 * r * j;
      const bool river = x < 1.6;
      const bool notch = x > 9.8 && y > 0.8;  // one low column at the right wall: not a riverbed
      const bool sand = y < 2.0 && !(river && y > 0.8) && !notch;
      const bool emb = !sand && y > 2.0 && x > 2.0 && x < 8.0;
      if (!sand && !emb) continue;
      Disc c{x, y, 0.3, (x >= 4.0 && x <= 6.0) ? -0.5 : -0.2, 0.0, emb ? 0 : 1};
      if (sand && y < 1.0 && x >= 2.4 && x <= 7.6) c.u = 1.0;
      d.push_back(c);
    }
  return d;
}

void write_synthetic(const fs::path& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir / "vtu");
  const auto discs = synthetic_discs();
  ryudo::io::PvdSeries pvd(dir / "particles.pvd");
  for (int snap = 0; snap < 2; ++snap) {
    std::vector<double> x, y, rad, disp, u;
    std::vector<int32_t> mat, ids;
    for (size_t k = 0; k < discs.size(); ++k) {
      const auto& c = discs[k];
      const double f = snap;  // snapshot 0: settled, snapshot 1: displaced
      x.push_back(c.x0 + f * c.dx);
      y.push_back(c.y0 + f * c.dy);
      rad.push_back(0.1);
      disp.insert(disp.end(), {f * c.dx, f * c.dy, 0.0});
      u.push_back(f * c.u);
      mat.push_back(c.mat);
      ids.push_back(static_cast<int32_t>(k));
    }
    const std::string rel = snap == 0 ? "vtu/particles_00000.vtu" : "vtu/particles_00001.vtu";
    ryudo::io::write_vtu(dir / rel, x, y, {{"radius_m", 1, rad}, {"displacement_m", 3, disp}, {"u_ratio", 1, u}},
                         {{"material", mat}, {"id", ids}});
    pvd.add(5.0 + snap, rel);
  }
  std::ostringstream h;
  h << "time_s,stage,kinetic_energy_J_per_m,unbalanced_ratio,contacts,base_disp_x_m,base_vel_x_m_per_s,"
       "base_acc_x_m_per_s2,crest_settlement_max_m,crest_settlement_mean_m,crest_dx_m,u_ratio_max,u_ratio_mean\n";
  h << "0.000000,settle,0,0.001,100,0,0,0,,,,0,0\n";
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.01 * k, w = 2 * M_PI * 2.0;
    h << t << ",shake,1,0.01,100," << -std::sin(w * t) / (w * w) << "," << -std::cos(w * t) / w << ","
      << std::sin(w * t) << "," << 0.5 * t << "," << 0.3 * t << "," << 0.3 * t << "," << t << "," << 0.5 * t << "\n";
  }
  ryudo::write_file_atomic(dir / "history.csv", h.str());
  ryudo::write_file_atomic(dir / "summary.json",
                           "{\"version\": \"test\", \"case\": \"synthetic\", \"schema\": 1, \"discs\": " +
                               std::to_string(discs.size()) +
                               ", \"crest_settlement_m\": 0.5, \"H_m\": 1.0, \"shake_duration_s\": 1.0, "
                               "\"base_pga_m_per_s2\": 1.0, \"motion\": \"sine 1 m/s² at 2 Hz for 1 s\", "
                               "\"wall_time_s\": 0.1, \"crest_settlement_over_H\": 0.5, "
                               "\"slip_method\": \"fellenius\", \"slip_kh\": 0.18, \"slip_min_depth_m\": 1, "
                               "\"slip_through_x_m\": 5.0, \"slip_fs_kh\": 0.85, \"slip_fs_kh_xc_m\": 4.5, "
                               "\"slip_fs_kh_yc_m\": 9.3, \"slip_fs_kh_R_m\": 7.8, "
                               "\"slip_fs_kh_direction\": \"toward -x (river side)\", \"slip_fs_du\": 0.7, "
                               "\"slip_fs_du_xc_m\": 5.5, \"slip_fs_du_yc_m\": 8.0, \"slip_fs_du_R_m\": 7.0, "
                               "\"slip_fs_du_direction\": \"toward +x (land side)\", "
                               "\"table4_settlement_from_fs_kh_over_H\": 0.25, "
                               "\"table4_settlement_from_fs_du_over_H\": 0.5, "
                               "\"table4_fs_du_class\": \"0.6 < Fs <= 0.8\", \"table4_fs_kh_class\": \"Fs <= 0.8\", "
                               "\"table4_rule\": \"interval rule\"}\n");
  ryudo::write_file_atomic(dir / "resolved.toml",
                           "schema = 1\n[geometry]\nkind = \"box\"\nwater_level_m = 2.0\n"
                           "[materials.embankment]\ngroup = \"emb\"\n[materials.sand]\ngroup = \"sand\"\n"
                           "[motion]\nkind = \"sine\"\namplitude_m_per_s2 = 1.0\nfrequency_Hz = 2.0\n"
                           "[outputs]\ncrest = [2.4, 7.6]\nH_m = 1.0\n");
}

}  // namespace

TEST_CASE("report: figures computed from a synthetic run folder match the values built into it", "[report]") {
  const fs::path dir = "test_out/report/synthetic";
  write_synthetic(dir);
  auto r = run_ryudo("report " + dir.string());
  INFO(r.output);
  REQUIRE(r.rc == 0);
  for (const auto& f : kFigures) {
    INFO(f);
    CHECK(is_png(dir / "png" / f));
    CHECK(fs::file_size(dir / "png" / f) > 10000);
  }
  const std::string md = ryudo::read_file(dir / "report.md");
  // crest discs: the top 2R of x ∈ [2.5, 7.5] (the embankment's top rows); centre window x ∈ [4, 6]
  CHECK(derived_value(md, "crest settlement, maximum") == Approx(0.5).epsilon(1e-9));
  CHECK(derived_value(md, "crest settlement, 2 m centre mean") == Approx(0.5).epsilon(1e-9));
  const double wmean = derived_value(md, "crest settlement, mean over the window");
  CHECK(wmean > 0.2 + 1e-3);
  CHECK(wmean < 0.5 - 1e-3);
  // crest columns at x = 2.5, 2.7, … 7.5 (26), of which 4.1 … 5.9 (10) settle 0.5 m and 16 settle 0.2 m
  CHECK(wmean == Approx((10 * 0.5 + 16 * 0.2) / 26.0).epsilon(1e-8));  // report.md prints 9 digits
  CHECK(derived_value(md, "crest horizontal displacement") == Approx(0.3).epsilon(1e-9));
  CHECK(derived_value(md, "river-side toe horizontal displacement") == Approx(0.3).epsilon(1e-9));
  CHECK(derived_value(md, "land-side toe horizontal displacement") == Approx(0.3).epsilon(1e-9));
  // half of the wet rows under the crest window are at U/σ_ini = 1; the riverbed strip has none
  CHECK(derived_value(md, "area fraction U/σ_ini ≥ 0.8 under the crest") == Approx(0.5).epsilon(1e-9));
  CHECK(derived_value(md, "area fraction U/σ_ini ≥ 0.8 under the riverbed") == Approx(0.0).margin(1e-12));
  // a 1 m/s² sine at 2 Hz: the 5 % PSA peaks near T = 0.5 s at about 1/(2ζ) = 10 m/s² (fewer cycles: less)
  const double psa = derived_value(md, "base PSA (5 %), maximum");
  CHECK(psa > 2.0);
  CHECK(psa < 10.0);
  // the circular-slip block beside the DEM settlement (Table 4), from the summary's own numbers
  CHECK_THAT(md, Catch::Contains("## Circular slip beside the DEM (Table 4)"));
  CHECK_THAT(md, Catch::Contains("| Fs(k_h = 0.18) | 0.850 | (4.5, 9.3, 7.8), toward the river | – | expected settlement "
                                 "0.25H = 0.25 m |"));
  CHECK_THAT(md, Catch::Contains("| 0.700 | (5.5, 8.0, 7.0), toward the land | – | expected settlement 0.5H = 0.50 m |"));
  CHECK_THAT(md, Catch::Contains("| DEM crest settlement, maximum over the crest discs | 0.500 m = 0.500H | | | implies "
                                 "Fs(Δu): 0.6 < Fs <= 0.8; Fs(kh): Fs <= 0.8 |"));
  CHECK_THAT(md, Catch::Contains("| DEM crest settlement, 2 m crest-centre mean | 0.500 m = 0.500H |"));
  CHECK_THAT(md, Catch::Contains("Rule (settlement → Fs class): interval rule"));
  // every summary.json key is in the summary table
  for (const auto& k : json_keys(ryudo::read_file(dir / "summary.json"))) {
    INFO(k);
    CHECK(md.find("| `" + k + "` |") != std::string::npos);
  }
  CHECK(md.find("## Motion provenance") != std::string::npos);
}

TEST_CASE("report: end to end on a tiny box run", "[report]") {
  const std::string case_file = ryudo::test::source("tests/report/box/case.toml").string();
  auto run = run_ryudo("run " + case_file + " --out test_out/report --threads 1");
  INFO(run.output);
  REQUIRE(run.rc == 0);
  const fs::path dir = "test_out/report/report_box";
  auto r = run_ryudo("report " + dir.string());
  INFO(r.output);
  REQUIRE(r.rc == 0);
  for (const auto& f : kFigures) {
    INFO(f);
    CHECK(is_png(dir / "png" / f));
  }
  const std::string md = ryudo::read_file(dir / "report.md");
  const std::string sum = ryudo::read_file(dir / "summary.json");
  for (const auto& k : json_keys(sum)) {
    INFO(k);
    CHECK(md.find("| `" + k + "` |") != std::string::npos);
  }
  // the report's crest maximum, recomputed from the last snapshot, equals the run's own
  std::smatch m;
  REQUIRE(std::regex_search(sum, m, std::regex(R"re("crest_settlement_m"\s*:\s*([-+0-9.eE]+))re")));
  const double run_max = std::stod(m[1].str());
  CHECK(derived_value(md, "crest settlement, maximum") == Approx(run_max).margin(1e-6));
  CHECK(std::isfinite(derived_value(md, "crest settlement, 2 m centre mean")));
  // the linear law carries no pore pressure
  CHECK(derived_value(md, "largest U/σ_ini of a disc") == 0.0);
  CHECK(md.find("U/σ_ini is zero everywhere") != std::string::npos);
}

TEST_CASE("report: a folder that is not a run folder is bad input (exit 2)", "[report]") {
  const fs::path empty = "test_out/report/not_a_run";
  fs::remove_all(empty);
  fs::create_directories(empty);
  auto r = run_ryudo("report " + empty.string());
  CHECK(r.rc == 2);
  CHECK(r.output.find("summary.json") != std::string::npos);
  // summary.json present but no particle snapshots: report.py names the missing file
  ryudo::write_file_atomic(empty / "summary.json", "{\"case\": \"x\"}\n");
  r = run_ryudo("report " + empty.string());
  CHECK(r.rc == 2);
  CHECK(r.output.find("particles.pvd") != std::string::npos);
  // malformed summary.json: the line is named
  ryudo::write_file_atomic(empty / "summary.json", "{\"case\": \n");
  r = run_ryudo("report " + empty.string());
  CHECK(r.rc == 2);
  CHECK(r.output.find("line") != std::string::npos);
}
