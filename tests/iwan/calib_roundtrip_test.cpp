// Calibrated numbers are written with round-trip precision (issue #5, docs/effective-stress.md §7.4):
// a written file must parse back to the very doubles of the run that produced it. A file carrying
// κ = 22.568 for the loop's 22.5678… gave N_L 16 instead of 20.5 on the 424-disc specimen (§7.1).
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <regex>
#include <toml++/toml.h>

#include "core/error.hpp"
#include "coupling/simple_shear.hpp"
#include "../test_util.hpp"
#include "verification/element/calibrate.hpp"

using namespace ryudo::coupling;

namespace {
std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
// the value as TOML reads it (the case and specimen readers use toml++)
double toml_back(const std::string& text) {
  const toml::table t = toml::parse("x = " + text);
  const auto v = t["x"].value<double>();
  if (!v) throw std::runtime_error("not a TOML number: " + text);
  return *v;
}
}  // namespace

TEST_CASE("exact_number: every double parses back to itself, in TOML and with strtod", "[calib_roundtrip]") {
  std::vector<double> xs = {22.56781234567891, 0.1 + 0.2, 1.0, 0.0, -0.0, 1e-300, 5e-324, 1.7976931348623157e308,
                            0.45000000000000007, 1.0 / 3.0, 0.03134871234567, 98.133e6, -2.5, 1e22, 123456789012345680.0};
  std::mt19937_64 rng(5);
  while (xs.size() < 2000) {
    const std::uint64_t b = rng();
    double x;
    std::memcpy(&x, &b, sizeof x);
    if (std::isfinite(x)) xs.push_back(x);
  }
  int bad_toml = 0, bad_strtod = 0;
  for (double x : xs) {
    const std::string s = exact_number(x);
    if (bits(toml_back(s)) != bits(x)) ++bad_toml;
    if (bits(std::strtod(s.c_str(), nullptr)) != bits(x)) ++bad_strtod;
  }
  std::printf("exact_number: %zu doubles, TOML mismatches %d, strtod mismatches %d (tolerance 0); 22.56781234567891 -> %s, "
              "1.0 -> %s\n",
              xs.size(), bad_toml, bad_strtod, exact_number(22.56781234567891).c_str(), exact_number(1.0).c_str());
  CHECK(bad_toml == 0);
  CHECK(bad_strtod == 0);
  CHECK(exact_number(1.0) == "1.0");  // a TOML float, not an integer
  CHECK(toml::parse("x = " + exact_number(1.0))["x"].is_floating_point());
  // the old 5-digit format does not round-trip: the check above can fail
  CHECK(bits(toml_back(fmt::format("{:.5g}", 22.56781234567891))) != bits(22.56781234567891));
}

TEST_CASE("set_material_keys: a written specimen file reads back the exact calibrated doubles", "[calib_roundtrip]") {
  const std::string text = ryudo::test::slurp(ryudo::test::source("cases/cyclic_simple_shear/specimen_calibrated.toml"));
  REQUIRE(!text.empty());
  const double alpha = 0.031348712345678901, kappa = 22.567812345678901, beta = 0.45000000000000007, mu = 1.0,
               gtv = 1e-4;
  const std::string out = set_material_keys(
      text, {{"alpha", alpha}, {"beta", beta}, {"contact_G_factor", kappa}, {"rolling_friction", mu}, {"gamma_tv", gtv}},
      "specimen_calibrated.toml");
  const auto dir = std::filesystem::temp_directory_path() / "ryudo_calib_roundtrip";
  std::filesystem::create_directories(dir);
  const auto path = dir / "specimen_written.toml";
  {
    std::FILE* f = std::fopen(path.string().c_str(), "w");
    REQUIRE(f);
    std::fputs(out.c_str(), f);
    std::fclose(f);
  }
  const SimpleShearCase orig = read_simple_shear_case(ryudo::test::source("cases/cyclic_simple_shear/specimen_calibrated.toml").string());
  const SimpleShearCase c = read_simple_shear_case(path.string());
  std::printf("written specimen: alpha %s, beta %s, contact_G_factor %s, rolling_friction %.17g, gamma_tv %s\n",
              exact_number(c.spec.material.alpha.value()).c_str(), exact_number(c.spec.material.beta.value()).c_str(),
              exact_number(c.spec.material.contact_G_factor.value()).c_str(), c.spec.rolling_friction,
              exact_number(c.spec.material.gamma_tv.value()).c_str());
  CHECK(bits(c.spec.material.alpha.value()) == bits(alpha));  // replaced in place
  CHECK(bits(c.spec.material.beta.value()) == bits(beta));
  CHECK(bits(c.spec.material.contact_G_factor.value()) == bits(kappa));
  CHECK(bits(c.spec.rolling_friction) == bits(mu));
  CHECK(bits(c.spec.material.gamma_tv.value()) == bits(gtv));  // added by an earlier --write-specimen, replaced
  // everything else is the original file's
  CHECK(c.spec.material.tau_max.value() == orig.spec.material.tau_max.value());
  CHECK(c.spec.material.kn.value() == orig.spec.material.kn.value());
  CHECK(c.spec.radius == orig.spec.radius);
  CHECK(c.spec.seed == orig.spec.seed);
  CHECK(c.csr == orig.csr);
  CHECK(c.radii == orig.radii);
  CHECK(out.find("alpha = 0.0313487123456789") != std::string::npos);
  CHECK(out.find("#", out.find("alpha = ")) < out.find("\n", out.find("alpha = ")));  // its comment kept
  CHECK_THROWS_AS(set_material_keys("[specimen]\nwidth_m = 1.0\n", {{"alpha", 0.1}}, "x.toml"), ryudo::InputError);
  std::filesystem::remove_all(dir);
}

TEST_CASE("ryudo calibrate writes alpha and beta that parse back to the calibrator's doubles", "[calib_roundtrip]") {
  using namespace ryudo::verification::element;
  const auto dir = std::filesystem::temp_directory_path() / "ryudo_calib_roundtrip_cli";
  std::filesystem::remove_all(dir);
  const auto r = ryudo::test::run_ryudo("calibrate --fix-beta --quiet --out " + dir.string());
  REQUIRE(r.rc == 0);
  // the calibrator itself, with the command's options (Table 1/2, R_L20 0.21 at N = 20, β fixed)
  Options opt;
  opt.gamma_tv = ryudo::dem::contact::kDefaultGammaTv;
  opt.max_half_cycles = 2000;
  const CalibResult ref = calibrate_alpha(Material{}, opt, CalibTarget{0.21, 20});
  const toml::table t = toml::parse_file((dir / "calibrate" / "table2.toml").string());
  const double a = t["materials"]["table2"]["alpha"].value_or(-1.0), b = t["materials"]["table2"]["beta"].value_or(-1.0);
  std::smatch m;
  REQUIRE(std::regex_search(r.output, m, std::regex(R"(--set materials\.table2\.alpha=(\S+) --set materials\.table2\.beta=(\S+))")));
  const double a_set = std::strtod(m[1].str().c_str(), nullptr), b_set = std::strtod(m[2].str().c_str(), nullptr);
  std::printf("calibrate: alpha written %s, --set %s, calibrator %s (difference %.3g, tolerance 0 bits); beta %s\n",
              exact_number(a).c_str(), m[1].str().c_str(), exact_number(ref.alpha).c_str(), a - ref.alpha,
              exact_number(b).c_str());
  CHECK(ref.ok);
  CHECK(bits(a) == bits(ref.alpha));
  CHECK(bits(a_set) == bits(ref.alpha));
  CHECK(bits(b) == bits(ref.beta));
  CHECK(bits(b_set) == bits(ref.beta));
  std::filesystem::remove_all(dir);
}

TEST_CASE("set_table_keys: one table's keys set or added, a same-named key elsewhere and the comments untouched", "[calib_roundtrip]") {
  const std::string in =
      "# a specimen\n[specimen]\nradius_m = 0.30   # R\nalpha = 9.0\n\n[material]\nalpha = 0.1\n\n[test]\nmax_cycles = 100  # cap\n";
  auto out = set_table_keys(in, "test", {{"max_cycles", "120"}, {"frequency_Hz", "2.0"}}, "x.toml");
  CHECK(out.find("max_cycles = 120") != std::string::npos);
  CHECK(out.find("# cap") != std::string::npos);
  CHECK(out.find("frequency_Hz = 2.0") != std::string::npos);
  CHECK(out.find("max_cycles = 100") == std::string::npos);
  out = set_material_keys(out, {{"alpha", 0.25}}, "x.toml");
  CHECK(out.find("[material]\nalpha = 0.25\n") != std::string::npos);
  CHECK(out.find("alpha = 9.0") != std::string::npos);  // [specimen].alpha is another key
  out = set_table_keys(out, "specimen", {{"radius_m", exact_number(0.15)}}, "x.toml");
  CHECK(out.find("radius_m = 0.15") != std::string::npos);
  CHECK(out.find("# R") != std::string::npos);
  CHECK(out.rfind("# a specimen", 0) == 0);
  const auto t = toml::parse(out);
  CHECK(t["test"]["max_cycles"].value<int64_t>() == 120);
  CHECK(t["specimen"]["radius_m"].value<double>() == 0.15);
  CHECK_THROWS_AS(set_table_keys(in, "nosuch", {{"a", "1"}}, "x.toml"), ryudo::InputError);
}

TEST_CASE("calibrate --dem --write-specimen with --material is refused before any DEM run", "[calib_roundtrip]") {
  const auto r = ryudo::test::run_ryudo("calibrate --dem " + ryudo::test::source("cases/cyclic_simple_shear/specimen.toml").string() +
                                 " --material " + ryudo::test::source("cases/yodogawa_damaged/case.toml").string() +
                                 " --name No2_sand --write-specimen written_specimen.toml --out calib_ws");
  INFO(r.output);
  CHECK(r.rc == 2);
  CHECK(r.output.find("--write-specimen: given with --material") != std::string::npos);
  CHECK(r.output.find("calibrate --dem cases") == std::string::npos);  // no DEM stage started
  CHECK_FALSE(std::filesystem::exists("written_specimen.toml"));
}
