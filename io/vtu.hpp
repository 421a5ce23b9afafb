#pragma once
// VTU (VTK UnstructuredGrid, binary appended, raw) and PVD series writers. Files are written
// atomically. Array names carry units, e.g. "velocity_m_per_s".
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ryudo::io {

struct VtuArray {
  std::string name;
  int components = 1;         // 1 scalar, 3 vector
  std::vector<double> data;   // points × components
};

struct VtuIntArray {
  std::string name;
  std::vector<int32_t> data;
};

// Points (x, y, z = 0) as VTK_VERTEX cells (discs), or as VTK_LINE cells joining consecutive points
// when `polyline` (a beam).
void write_vtu(const std::filesystem::path& path, const std::vector<double>& x, const std::vector<double>& y,
               const std::vector<VtuArray>& arrays, const std::vector<VtuIntArray>& int_arrays = {},
               bool polyline = false);

// A PVD collection: one entry per snapshot, rewritten (atomically) on each add.
class PvdSeries {
 public:
  // Removes what a killed writer left beside pvd_path: "<name>.tmp.<pid>" files of this pvd and of the
  // snapshots in its folder and vtu/ whose process no longer runs on this host (a run owns its folder).
  explicit PvdSeries(std::filesystem::path pvd_path);
  void add(double time_s, const std::string& relative_file);
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace ryudo::io
