#pragma once
// The pile profile CSV every run with piles writes (pile_<k>.csv) and `ryudo pile-check` reads:
//   time_s,depth_m,w_m,theta_rad,N_N_per_m,M_Nm_per_m,V_N_per_m
// One row per node and output time. The beam only formats text; the caller writes the file.
#include <string>

#include "beam/beam.hpp"

namespace ryudo::beam {

inline constexpr const char* kProfileCsvHeader = "time_s,depth_m,w_m,theta_rad,N_N_per_m,M_Nm_per_m,V_N_per_m";

// Appends the rows of one output time; depth = s − head_height (the head at −h above ground for a
// pile meshed from its head down). M is EI·w'' (curvature), V and N from the element end forces.
void append_profile_csv(std::string& out, double time, const Profile& p, double head_height = 0.0);

}  // namespace ryudo::beam
