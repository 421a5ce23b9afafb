#include "verification/chang/reference.hpp"

#include <cctype>
#include <cmath>
#include <stdexcept>

namespace ryudo::verification {

Printed printed(const std::string& text) {
  // mantissa digits and the exponent of the last printed digit
  size_t i = 0;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
  int digits = 0, after_point = 0;
  bool point = false, leading = true;
  for (; i < text.size() && text[i] != 'e' && text[i] != 'E'; ++i) {
    const char c = text[i];
    if (c == '.') { point = true; continue; }
    if (!std::isdigit(static_cast<unsigned char>(c))) throw std::invalid_argument("printed: " + text);
    if (point) ++after_point;
    if (c == '0' && leading) continue;
    leading = false;
    ++digits;
  }
  int exponent = 0;
  if (i < text.size()) exponent = std::stoi(text.substr(i + 1));
  Printed p;
  p.value = std::stod(text);
  if (digits >= 7) {
    p.rel_tol = 1e-6;
  } else {
    const double half_unit = 0.5 * std::pow(10.0, exponent - after_point);
    p.rel_tol = half_unit / std::fabs(p.value);
  }
  return p;
}

}  // namespace ryudo::verification
