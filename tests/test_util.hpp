#pragma once
// Helpers for tests that run the `ryudo` program.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace ryudo::test {

struct Run {
  int rc = -1;
  std::string output;  // stdout and stderr together
};

inline Run run_ryudo(const std::string& args) {
  Run r;
  const std::string cmd = std::string("\"") + RYUDO_BINARY + "\" " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  int st = pclose(p);
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

inline std::filesystem::path source(const std::string& rel) { return std::filesystem::path(RYUDO_SOURCE_DIR) / rel; }

}  // namespace ryudo::test
