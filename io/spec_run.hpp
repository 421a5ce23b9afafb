#pragma once
// The run's own sections of a case as typed specs ([run], [walls], [stages.*], [outputs]), read once from
// the validated case (io::CaseFile: every key checked against the schema with its file, line, unit and
// range; a key left out has its schema default here, or nullopt where the default depends on other keys).
// The plan carries them (coupling::Plan::specs); the stages, the run loop and the extensions read these,
// not the case by key.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/case.hpp"
#include "io/motion.hpp"

namespace ryudo::io {

struct RunSpec {  // [run]
  long seed = 1, threads = 0, parallel_min_discs = 2000;
  std::optional<double> dt_s;  // absent: dt_safety·√(m_min/k_max)
  double dt_safety = 0.2;
  std::string rolling_stiffness, rolling_cap_rule;
  double gravity_m_per_s2 = 9.81;
};

struct WallsSpec {  // [walls]
  std::optional<double> kn, ks;  // N/m; absent: the largest material kn, and kn
  double friction_deg = 0;
  std::optional<double> base_friction_deg;  // absent: friction_deg
  std::optional<double> rolling_friction;   // absent: the disc's material's
  double kn_or(double kmax) const { return kn ? *kn : kmax; }
  double ks_or(double kn_wall) const { return ks ? *ks : kn_wall; }
};

struct StagesSpec {
  struct Pack {
    bool enabled = true;
    double tolerance = 0, mean_overlap = 0, max_overlap = 0;
    std::string placement = "stratified";  // stratified | random (dem::PackPlacement); the schema's default
  } pack;
  struct Settle {
    bool enabled = true;
    double tolerance = 0, t_max_s = 0, local_damping = 0;
    bool iwan_equilibrium = true;
    double iwan_min_time_s = 0, iwan_t_max_s = 0;
    std::optional<double> iwan_tolerance;  // absent: tolerance
    std::optional<double> iwan_rest_speed_m_per_s; double iwan_rest_time_s = 0;  // absent: no rest test (coupling/stages.cpp)
  } settle;
  struct Load {
    bool enabled = false;
    double ramp_s = 0, t_max_s = 0, tolerance = 0, local_damping = 0;
  } load;
  struct Shake {
    bool enabled = true;
    double local_damping = 0;
    std::string rough_base;  // none | fixed | bonded
    std::optional<double> duration_s;  // absent: the record's window (motion.kind = file), else 10 s
  } shake;
};

struct OutputsSpec {  // [outputs], the keys the run loop schedules by
  double vtu_interval_s = 0, history_interval_s = 0, checkpoint_interval_s = 0;
  std::optional<std::pair<double, double>> crest;  // [x_min, x_max] (checked by io::check_case)
  std::optional<double> H_m;
  bool slip = true;                          // the end-of-run slip block (crest and H given)
  std::string slip_method = "fellenius";     // fellenius | bishop
  double slip_kh = 0.18;
};

// [outputs] alone (the slip block of a run reads it).
OutputsSpec read_outputs_spec(const CaseFile& cs);

struct CaseMotionSpec {  // [motion]
  std::string kind;  // sine | file
  double amplitude_m_per_s2 = 0, frequency_Hz = 0;  // sine
  std::optional<double> cycles;                      // sine; absent: the shake duration
  int polarity = 1;                                  // +1 or -1 (0 refused)
  MotionSpec record;  // kind = file: how the record is processed; its path is resolved (CaseFile::file) only when the
                      // record is read, since a resume takes the processed record from its checkpoint and opens no file
  bool stand_in = false;
  std::string stand_in_for;
};

struct GeometrySpec {  // [geometry]: the walls, the box, the water table (the regions: io::Geometry)
  std::string kind;              // box | gmsh
  bool periodic_x = false;       // box only (refused with gmsh)
  double width_m = 0, height_m = 0;  // box
  // gmsh: geometry.file is resolved (CaseFile::file, which checks that it exists) only where the .geo is read, since a
  // resume takes the geometry from its checkpoint and opens no file
  std::vector<std::string> walls;  // gmsh: the wall curves
  std::string base;              // gmsh: geometry.base, else the first of walls (one of them is required)
  // the water table, at most one of (absent: none): a polyline, a level, a physical curve of the geometry
  std::optional<std::vector<Vec2>> water_table;
  std::optional<double> water_level_m;
  std::optional<std::string> water_table_curve;
};

// [geometry] alone (ryudo slip reads a case's section from it).
GeometrySpec read_geometry_spec(const CaseFile& cs);

struct RunSpecs {
  GeometrySpec geometry;
  RunSpec run;
  WallsSpec walls;
  StagesSpec stages;
  OutputsSpec outputs;
  CaseMotionSpec motion;
  std::optional<std::string> ground_file;  // ground.file as written (io::read_case_ground resolves and reads it)
};

RunSpecs read_run_specs(const CaseFile& cs);

}  // namespace ryudo::io
