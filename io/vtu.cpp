#include "io/vtu.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>

#include <fmt/format.h>

#include <cstring>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace ryudo::io {

namespace {
template <class T>
void append_block(std::string& blob, const T* data, size_t count) {
  uint64_t bytes = count * sizeof(T);
  blob.append(reinterpret_cast<const char*>(&bytes), sizeof(bytes));
  blob.append(reinterpret_cast<const char*>(data), bytes);
}
}  // namespace

void write_vtu(const std::filesystem::path& path, const std::vector<double>& x, const std::vector<double>& y,
               const std::vector<VtuArray>& arrays, const std::vector<VtuIntArray>& int_arrays, bool polyline) {
  const size_t n = x.size();
  if (y.size() != n) throw Error(ExitCode::bad_input, "write_vtu: x and y differ in size");
  std::string xml, blob;
  size_t offset = 0;
  auto next = [&]() { size_t o = offset; offset = blob.size(); return o; };
  xml += "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
         "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid>\n";
  const size_t ncells = polyline ? (n > 0 ? n - 1 : 0) : n;
  xml += fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, ncells);
  // points
  std::vector<double> pts(3 * n);
  for (size_t i = 0; i < n; ++i) { pts[3 * i] = x[i]; pts[3 * i + 1] = y[i]; pts[3 * i + 2] = 0; }
  append_block(blob, pts.data(), pts.size());
  xml += fmt::format("<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" offset=\"{}\"/></Points>\n", next());
  // cells
  std::vector<int64_t> conn, offs;
  std::vector<uint8_t> types;
  if (polyline) {
    for (size_t i = 0; i < ncells; ++i) { conn.push_back(i); conn.push_back(i + 1); offs.push_back(2 * (i + 1)); types.push_back(3); }
  } else {
    for (size_t i = 0; i < n; ++i) { conn.push_back(i); offs.push_back(i + 1); types.push_back(1); }
  }
  xml += "<Cells>\n";
  append_block(blob, conn.data(), conn.size());
  xml += fmt::format("<DataArray type=\"Int64\" Name=\"connectivity\" format=\"appended\" offset=\"{}\"/>\n", next());
  append_block(blob, offs.data(), offs.size());
  xml += fmt::format("<DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" offset=\"{}\"/>\n", next());
  append_block(blob, types.data(), types.size());
  xml += fmt::format("<DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" offset=\"{}\"/>\n", next());
  xml += "</Cells>\n<PointData>\n";
  for (const auto& a : arrays) {
    if (a.data.size() != n * a.components)
      throw Error(ExitCode::bad_input, fmt::format("write_vtu: array {} has {} values for {} points", a.name, a.data.size(), n));
    if (a.components == 3 || a.components == 1) {
      append_block(blob, a.data.data(), a.data.size());
    }
    xml += fmt::format("<DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" offset=\"{}\"/>\n",
                       a.name, a.components, next());
  }
  for (const auto& a : int_arrays) {
    if (a.data.size() != n) throw Error(ExitCode::bad_input, "write_vtu: int array " + a.name + " has the wrong size");
    append_block(blob, a.data.data(), a.data.size());
    xml += fmt::format("<DataArray type=\"Int32\" Name=\"{}\" format=\"appended\" offset=\"{}\"/>\n", a.name, next());
  }
  xml += "</PointData>\n</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_";
  AtomicFile f(path);
  f.write(xml);
  f.write(blob);
  f.write("\n</AppendedData>\n</VTKFile>\n");
  f.commit();
}

PvdSeries::PvdSeries(std::filesystem::path pvd_path) : path_(std::move(pvd_path)) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir = path_.has_parent_path() ? path_.parent_path() : fs::path(".");
  for (const fs::path& d : {dir, dir / "vtu"}) {
    if (!fs::is_directory(d, ec)) continue;
    for (const auto& e : fs::directory_iterator(d, ec)) {
      const std::string n = e.path().filename().string();
      const auto at = n.rfind(".tmp.");
      if (at == std::string::npos || !e.is_regular_file(ec)) continue;
      const std::string stem = n.substr(0, at), pid_text = n.substr(at + 5);
      if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos || pid_text.size() > 9) continue;
      if (!(stem == path_.filename().string() || stem.size() > 4 && stem.compare(stem.size() - 4, 4, ".vtu") == 0)) continue;
      const pid_t pid = static_cast<pid_t>(std::stol(pid_text));
      if (pid == ::getpid() || (::kill(pid, 0) == 0 || errno == EPERM)) continue;  // its writer still runs
      fs::remove(e.path(), ec);
    }
  }
}

void PvdSeries::add(double t, const std::string& file) {
  entries_.emplace_back(t, file);
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (auto& [time, f] : entries_)
    s += fmt::format("  <DataSet timestep=\"{:.9g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", time, f);
  s += "</Collection>\n</VTKFile>\n";
  write_file_atomic(path_, s);
}

}  // namespace ryudo::io
