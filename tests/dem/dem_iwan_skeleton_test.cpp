// The hyperbolic skeleton's integrals as the Iwan closed form evaluates them every step
// (contact::Hyperbola::terms, x = |a|/γ_r ≥ 0): inv1 = 1/(1+x), g = x − ln(1+x) = F/c and
// d = 2g − x²/(1+x) = D/c against a long-double reference (the Taylor series below x = 0.1, where the
// closed forms cancel, the closed forms in long double above). Below x = √2 − 1 each must be correct
// to a few ulp relative: g ~ x²/2 and d ~ x³/3 as x → 0, where the textbook forms x − log1p(x) and
// 2x − 2 log1p(x) − x²/(1+x) in double lose their digits (printed beside, not checked); above, to a few
// ulp times the condition number of the closed form it uses.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#include "dem/contact/iwan.hpp"

using ryudo::dem::contact::Hyperbola;

namespace {

struct Ref {
  long double inv1, g, d;
};

Ref reference(long double x) {
  Ref r;
  r.inv1 = 1.0L / (1.0L + x);
  if (x < 0.1L) {  // x − ln(1+x) = Σ_{k≥2} (−1)^k x^k/k,  d = Σ_{k≥3} (−1)^(k+1) (k−2)/k x^k
    long double g = 0, d = 0, xk = x * x;
    for (int k = 2; k < 60; ++k) {
      const long double sg = (k % 2 == 0) ? 1.0L : -1.0L;
      g += sg * xk / k;
      if (k >= 3) d += -sg * (k - 2) * xk / k;
      xk *= x;
    }
    r.g = g;
    r.d = d;
  } else {
    r.g = x - std::log1p(x);
    r.d = 2.0L * r.g - x * x / (1.0L + x);
  }
  return r;
}

double rel(double v, long double ref) {
  if (ref == 0) return v == 0 ? 0.0 : 1.0;
  return static_cast<double>(std::fabs((static_cast<long double>(v) - ref) / ref));
}

}  // namespace

TEST_CASE("Hyperbola::terms: 1/(1+x), x - ln(1+x) and 2(x - ln(1+x)) - x^2/(1+x) to a few ulp for every x >= 0") {
  std::vector<double> xs;
  for (int i = 0; i <= 24000; ++i) xs.push_back(std::pow(10.0, -12.0 + 18.0 * i / 24000.0));  // 1e-12 … 1e6
  for (double x0 : {std::sqrt(2.0) - 1.0, 1.0, 0.1}) {  // both sides of the k = 0 / k = 1 switch, the reference's
    double x = x0;
    for (int i = 0; i < 200; ++i) x = std::nextafter(x, 0.0);
    for (int i = 0; i < 400; ++i, x = std::nextafter(x, 2.0)) xs.push_back(x);
  }
  // x < √2 − 1 (fl(1 + x) < √2: the forms without cancellation): relative error; above, the closed forms x − ln(1+x) and
  // 2g − x²/(1+x) are used, whose rounding is amplified by their condition numbers (x + ln(1+x))/g and
  // (2g + x²/(1+x))/d (≤ 12 and ≤ 10 at x = √2 − 1, → 1 and 2 as x grows): error / condition number there
  double e_inv = 0, e_g = 0, e_d = 0, x_g = 0, x_d = 0, e_g1 = 0, e_d1 = 0, raw_g1 = 0, raw_d1 = 0;
  double old_g = 0, old_d = 0;  // the textbook forms in double, for the record
  bool nonneg = true;
  for (double x : xs) {
    const Hyperbola::Terms t = Hyperbola::terms(x);
    const Ref r = reference(x);
    e_inv = std::max(e_inv, rel(t.inv1, r.inv1));
    if (1.0 + x < std::sqrt(2.0)) {  // the k = 0 side of terms(): fl(1 + x) < √2
      if (rel(t.g, r.g) > e_g) { e_g = rel(t.g, r.g); x_g = x; }
      if (rel(t.d, r.d) > e_d) { e_d = rel(t.d, r.d); x_d = x; }
    } else {
      const double cg = static_cast<double>((x + std::log1p(static_cast<long double>(x))) / r.g);
      const double cd = static_cast<double>((2.0L * r.g + x * static_cast<long double>(x) * r.inv1) / r.d);
      raw_g1 = std::max(raw_g1, rel(t.g, r.g));
      raw_d1 = std::max(raw_d1, rel(t.d, r.d));
      e_g1 = std::max(e_g1, rel(t.g, r.g) / cg);
      e_d1 = std::max(e_d1, rel(t.d, r.d) / cd);
    }
    nonneg = nonneg && t.g >= 0 && t.d >= 0;
    const double l = std::log1p(x), inv = 1.0 / (1.0 + x);
    if (x >= 1e-6) {
      old_g = std::max(old_g, rel(x - l, r.g));
      old_d = std::max(old_d, rel(2.0 * x - 2.0 * l - x * x * inv, r.d));
    }
  }
  const double ulp = 0x1p-52;
  std::printf("Hyperbola::terms over %zu points, x in [1e-12, 1e6], tolerance %.2e (8 ulp): max relative error "
              "1/(1+x) %.2e; x < sqrt2-1: g %.2e (x = %.3g), d %.2e (x = %.3g); x >= sqrt2-1, error over the "
              "condition number: g %.2e, d %.2e (raw %.2e, %.2e)\n",
              xs.size(), 8 * ulp, e_inv, e_g, x_g, e_d, x_d, e_g1, e_d1, raw_g1, raw_d1);
  std::printf("  the textbook forms with log1p for x >= 1e-6 (not checked): g %.2e, d %.2e\n", old_g, old_d);
  CHECK(e_inv <= 8 * ulp);
  CHECK(e_g <= 8 * ulp);
  CHECK(e_d <= 8 * ulp);
  CHECK(e_g1 <= 8 * ulp);
  CHECK(e_d1 <= 8 * ulp);
  CHECK(nonneg);
  const Hyperbola::Terms z = Hyperbola::terms(0.0);
  CHECK(z.inv1 == 1.0);
  CHECK(z.g == 0.0);
  CHECK(z.d == 0.0);

  // eval(a) = {f, F, D} from the terms, odd f, even F and D
  const Hyperbola h = Hyperbola::make(58.83e6, 87.1e3);
  for (double a : {-3e-2, -1.5e-3, -1e-7, 2e-9, 1e-5, 1.48e-3, 0.2}) {
    const Hyperbola::Eval e = h.eval(a);
    const long double x = std::fabs(a) * static_cast<long double>(h.inv_gamma_r);
    const Ref r = reference(x);
    const long double c = h.c;
    CHECK(rel(e.f, h.G0 * a * r.inv1) <= 16 * ulp);
    CHECK(rel(e.F, c * r.g) <= 16 * ulp);
    CHECK(rel(e.D, c * r.d) <= 16 * ulp);
    CHECK(h.eval(-a).f == -e.f);
    CHECK(h.eval(-a).F == e.F);
    CHECK(h.eval(-a).D == e.D);
  }
}
