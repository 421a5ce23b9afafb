#pragma once
// Shared by the kill-and-resume tests: summary.json as key -> raw value text, the comparison of two
// finished runs, and a run killed (SIGKILL) as soon as a given checkpoint appears.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "coupling/pipeline.hpp"
#include "tests/test_util.hpp"

namespace ryudo::test {

// summary.json as key -> raw value text (flat object)
inline std::map<std::string, std::string> summary(const std::filesystem::path& p) {
  std::map<std::string, std::string> m;
  const std::string s = read_file(p);
  std::regex kv("\"([^\"]+)\"\\s*:\\s*(\"[^\"]*\"|[^,}\\n]+)");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), kv); it != std::sregex_iterator(); ++it)
    m[(*it)[1]] = (*it)[2];
  return m;
}

// Compares two finished runs: history.csv, particles.pvd, every VTU and the top-level files of `a`
// that `extra` accepts byte for byte, the summary field by field except the cost and provenance
// fields. `files` is the number of files compared. Returns the number of differences.
// `paths_differ`: the two runs read their case from different folders, so the summary's file names
// (motion, motion_file) are not compared.
inline int compare_runs(const std::filesystem::path& a, const std::filesystem::path& b, int& files,
                        const std::function<bool(const std::string&)>& extra = {}, bool paths_differ = false) {
  namespace fs = std::filesystem;
  std::vector<fs::path> names = {"history.csv", "particles.pvd"};
  if (extra)
    for (auto& e : fs::directory_iterator(a)) {
      const std::string f = e.path().filename().string();
      if (e.is_regular_file() && f != "history.csv" && f != "particles.pvd" && extra(f)) names.push_back(f);
    }
  for (auto& e : fs::directory_iterator(a / "vtu")) names.push_back(fs::path("vtu") / e.path().filename());
  int d = 0;
  files = 0;
  for (const auto& f : names) {
    ++files;
    if (!fs::exists(b / f) || read_file(a / f) != read_file(b / f)) {
      ++d;
      UNSCOPED_INFO(f.string() << " differs");
    }
  }
  int na = 0, nb = 0;
  for (auto& e : fs::directory_iterator(a / "vtu")) (void)e, ++na;
  for (auto& e : fs::directory_iterator(b / "vtu")) (void)e, ++nb;
  d += na != nb;
  auto sa = summary(a / "summary.json"), sb = summary(b / "summary.json");
  for (const char* k : {"wall_time_s", "peak_rss_bytes", "threads", "threads_used", "resumed_from"}) {
    sa.erase(k);
    sb.erase(k);
  }
  for (auto* m : {&sa, &sb})  // per-phase wall times (time_*_s): cost, not result
    for (auto it = m->begin(); it != m->end();) it = it->first.rfind("time_", 0) == 0 ? m->erase(it) : std::next(it);
  if (paths_differ)
    for (const char* k : {"motion", "motion_file"}) {
      sa.erase(k);
      sb.erase(k);
    }
  for (const auto& [k, v] : sa)
    if (!sb.count(k) || sb[k] != v) {
      ++d;
      UNSCOPED_INFO("summary " << k << ": " << v << " vs " << (sb.count(k) ? sb[k] : "absent"));
    }
  d += sa.size() != sb.size();
  return d;
}

// `ryudo ARGS` killed (SIGKILL, by this test) as soon as the checkpoint `cp` appears; its output goes
// to `cp`'s folder's parent as kill.log. The product has no hook for it.
inline Run run_killed(const std::string& args, const std::filesystem::path& cp) {
  std::filesystem::create_directories(cp.parent_path().parent_path());
  return run_killed_at(args, cp, cp.parent_path().parent_path() / (cp.stem().string() + "_kill.log"));
}

}  // namespace ryudo::test
