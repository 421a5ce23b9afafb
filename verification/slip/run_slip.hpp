#pragma once
// The circular-slip method on the very section a DEM case shakes (docs/slip.md):
//   * the slip section from a case file and its geometry (the layers' gmsh surfaces, phi_deg,
//     c_Pa, R_L20, the water table, outputs.H_m and outputs.crest);
//   * Δu from a finished DEM run: U/σ_ini of each disc at the end of the run, placed at the
//     disc's position at the start of shaking (decisions.md G), read from the run's last particle
//     snapshot (position − displacement_m, u_ratio);
//   * the block `ryudo run` adds to summary.json at the end of a dike run: Fs(kh), Fs(Δu) from the
//     run's own excess pore pressure and from F_L, their circles and Table 4 classes.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/vec2.hpp"
#include "slip/circular.hpp"

namespace ryudo::io { class CaseFile; class JsonObject; struct Geometry; }

namespace ryudo::verification::sliprun {

struct CaseSection {
  slip::Section section;
  std::string name;
  double H = std::numeric_limits<double>::quiet_NaN();        // outputs.H_m
  double crest_x = std::numeric_limits<double>::quiet_NaN();  // centre of outputs.crest
  slip::SearchOptions search;
};

// Which material keeps the case from a slip analysis: "" when every material has phi_deg (and
// optionally c_Pa), else the first material key without strength.
std::string material_without_strength(const io::CaseFile& cf);

// The section of the case. Throws InputError naming the case file and key for a material
// without strength, a group missing from the geometry, a bad water-table curve. `geometry`: the
// section's geometry as the run read it (a run's summary never reads the geometry file again);
// null: read from the case's geometry keys.
CaseSection from_case(const io::CaseFile& cf, const io::Geometry* geometry = nullptr);

// Disc points (settled position, U/σ_ini at the end) with a neighbour grid.
struct DuPoints {
  std::vector<Vec2> p;
  std::vector<double> ru;
  std::string source;  // the file they came from
  double cell = 1.5, x0 = 0, y0 = 0;
  int nx = 0, ny = 0;
  std::vector<std::vector<int>> grid;
  void build_grid();
  // Mean U/σ_ini of the discs within `cell` (1.5 m) of q, else of the nearest disc within 4 cells
  // (0 when none).
  double at(Vec2 q) const;
};

// From RUN_DIR: `slip_du_points.csv` (x_m,y_m,u_ratio) when present, else the last snapshot of
// `particles.pvd`. Throws InputError naming the file when neither can be read.
std::shared_ptr<DuPoints> du_points_from_run(const std::filesystem::path& run_dir);

// The last VTU snapshot of RUN_DIR/particles.pvd (ryudo's own binary-appended format) as points.
std::shared_ptr<DuPoints> du_points_from_vtu(const std::filesystem::path& vtu);

// Adds the slip block to a run's summary (called by `ryudo run` before summary.json is written):
//   slip_method, slip_kh, slip_fs_kh (+ its circle: slip_fs_kh_xc_m, _yc_m, _R_m, _x_entry_m,
//   _x_exit_m, _direction), slip_fs_du (Δu from this run, + circle), slip_fs_du_FL (Δu from F_L,
//   + circle), table4_settlement_from_fs_kh_over_H, table4_settlement_from_fs_du_over_H,
//   table4_settlement_from_fs_du_FL_over_H, slip_wall_time_s; or slip_skipped with the reason.
// Skipped (with a log line, no error) when the case has no crest window or H (outputs.crest,
// outputs.H_m), when outputs.slip is false, or when a material has no strength keys.
void add_to_run_summary(const io::CaseFile& cf, const std::filesystem::path& run_dir, io::JsonObject& j,
                        const io::Geometry* geometry = nullptr);

}  // namespace ryudo::verification::sliprun
