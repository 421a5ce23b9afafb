#include "beam/profile_csv.hpp"

#include <fmt/format.h>

namespace ryudo::beam {

void append_profile_csv(std::string& out, double time, const Profile& p, double head_height) {
  for (size_t i = 0; i < p.s.size(); ++i)
    out += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", time, p.s[i] - head_height, p.w[i],
                       p.theta[i], p.N[i], p.M[i], p.V[i]);
}

}  // namespace ryudo::beam
