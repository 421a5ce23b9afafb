// Table 4 classifier: both directions, both rules, the boundaries and the printed rule.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.hpp"
#include "io/json.hpp"
#include "verification/table4.hpp"

using namespace ryudo::verification::table4;

TEST_CASE("Fs -> expected crest settlement class", "[table4]") {
  CHECK(from_fs(Method::kh, 1.2).settlement_over_H == 0);
  CHECK(from_fs(Method::kh, 1.0).settlement_over_H == 0.25);  // 0.8 < Fs <= 1.0
  CHECK(from_fs(Method::kh, 0.8).settlement_over_H == 0.5);   // Fs <= 0.8
  CHECK(from_fs(Method::kh, 0.1).settlement_over_H == 0.5);   // no 0.75H class for Fs(kh)
  CHECK(from_fs(Method::du, 1.0001).settlement_over_H == 0);
  CHECK(from_fs(Method::du, 0.8).settlement_over_H == 0.5);
  CHECK(from_fs(Method::du, 0.6000001).settlement_over_H == 0.5);
  CHECK(from_fs(Method::du, 0.6).settlement_over_H == 0.75);
  CHECK(from_fs(Method::du, 0.0).settlement_over_H == 0.75);
  CHECK(from_fs(Method::du, 0.7).fs_text == "0.6 < Fs <= 0.8");
  CHECK(from_fs(Method::du, 2.0).fs_text == "1.0 < Fs");
  CHECK(from_fs(Method::du, 0.3).fs_text == "Fs <= 0.6");
  CHECK_THROWS_AS(from_fs(Method::du, NAN), ryudo::InputError);
  CHECK_THROWS_AS(from_fs(Method::du, -1), ryudo::InputError);
}

TEST_CASE("settlement -> Fs class, the paper's cases (theory.md 8.3)", "[table4]") {
  CHECK(from_settlement(Method::du, 0.47).fs_text == "0.6 < Fs <= 0.8");
  CHECK(from_settlement(Method::du, 0.47, Rule::nearest).fs_text == "0.6 < Fs <= 0.8");
  CHECK(from_settlement(Method::du, 0.70).fs_text == "Fs <= 0.6");
  CHECK(from_settlement(Method::du, 0.70, Rule::nearest).fs_text == "Fs <= 0.6");
  CHECK(from_settlement(Method::du, 0.54).fs_text == "Fs <= 0.6");
  CHECK(from_settlement(Method::du, 0.54, Rule::nearest).fs_text == "0.6 < Fs <= 0.8");
}

TEST_CASE("interval rule boundaries", "[table4]") {
  CHECK(from_settlement(Method::du, 0).index == 0);
  CHECK(from_settlement(Method::du, -0.01).index == 0);
  CHECK(from_settlement(Method::du, 1e-9).index == 1);
  CHECK(from_settlement(Method::du, 0.25).index == 1);
  CHECK(from_settlement(Method::du, 0.2500001).index == 2);
  CHECK(from_settlement(Method::du, 0.5).index == 2);
  CHECK(from_settlement(Method::du, 0.5000001).index == 3);
  CHECK(from_settlement(Method::du, 5).index == 3);
  CHECK(from_settlement(Method::kh, 0.3).index == 2);
  CHECK(from_settlement(Method::kh, 0.9).index == 2);
  CHECK_THROWS_AS(from_settlement(Method::du, NAN), ryudo::InputError);
}

TEST_CASE("nearest-class rule: ties go to the larger settlement", "[table4]") {
  CHECK(from_settlement(Method::du, 0.124, Rule::nearest).index == 0);
  CHECK(from_settlement(Method::du, 0.125, Rule::nearest).index == 1);
  CHECK(from_settlement(Method::du, 0.375, Rule::nearest).index == 2);
  CHECK(from_settlement(Method::du, 0.625, Rule::nearest).index == 3);
  CHECK(from_settlement(Method::du, 0.624, Rule::nearest).index == 2);
  CHECK(from_settlement(Method::kh, 0.9, Rule::nearest).index == 2);
}

TEST_CASE("the rule prints as text and goes into summary.json", "[table4]") {
  const std::string t = rule_text(Method::du, Rule::interval);
  CHECK_THAT(t, Catch::Contains("interval"));
  CHECK_THAT(t, Catch::Contains("0.25 < s/H <= 0.50 -> 0.6 < Fs <= 0.8"));
  CHECK_THAT(rule_text(Method::du, Rule::nearest), Catch::Contains("0.375 <= s/H < 0.625"));
  ryudo::io::JsonObject j;
  add_settlement(j, 0.47);
  add_safety_factors(j, 0.85, 0.55);
  const std::string s = j.dump();
  CHECK_THAT(s, Catch::Contains("\"table4_fs_du_class\""));
  CHECK_THAT(s, Catch::Contains("0.6 < Fs <= 0.8"));
  CHECK_THAT(s, Catch::Contains("\"table4_rule\""));
  CHECK_THAT(s, Catch::Contains("\"table4_settlement_from_fs_du_over_H\""));
  CHECK(rule_from_string("nearest") == Rule::nearest);
  CHECK_THROWS_AS(rule_from_string("closest"), ryudo::InputError);
}
