// `cmake --install`: the installed ryudo (PREFIX/bin/ryudo) runs from any folder on its own data,
// PREFIX/share/ryudo/{cases,tools,shared}, found beside the executable before the source tree it was
// built from (io::install_data_dir). The test installs this build into a temporary prefix, then changes
// the installed copies and checks that the installed program uses them (and not the checkout's).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/atomic_file.hpp"
#include "tests/test_util.hpp"

namespace fs = std::filesystem;
using ryudo::write_file_atomic;

namespace {
ryudo::test::Run sh(const std::string& cmd, const fs::path& cwd) {
  ryudo::test::Run r;
  FILE* p = popen(("cd \"" + cwd.string() + "\" && " + cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int st = pclose(p);
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}
}  // namespace

TEST_CASE("cmake --install gives a ryudo that runs from any folder on its installed cases and tools", "[report][install]") {
  const fs::path tmp = fs::temp_directory_path() / ("ryudo_install_" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  const fs::path prefix = tmp / "prefix", cwd = tmp / "cwd";
  fs::create_directories(cwd);
  const fs::path build = fs::path(RYUDO_BINARY).parent_path();
  const auto inst = sh("cmake --install \"" + build.string() + "\" --prefix \"" + prefix.string() + "\"", cwd);
  INFO(inst.output);
  REQUIRE(inst.rc == 0);
  const fs::path bin = prefix / "bin" / "ryudo", data = prefix / "share" / "ryudo";
  REQUIRE(fs::exists(bin));
  for (const char* d : {"cases/single_pile/case1.toml", "tools/report.py", "shared/README.md"}) CHECK(fs::exists(data / d));
  CHECK(fs::exists(prefix / "share" / "doc" / "ryudo" / "case-format.md"));
  const std::string env = "env -u RYUDO_ROOT -u RYUDO_TOOLS ";
  CHECK(sh(env + "\"" + bin.string() + "\" --version", cwd).rc == 0);

  // the installed tools/: `ryudo report` runs the installed report.py
  write_file_atomic(data / "tools" / "report.py", "print('the installed report.py')\n");
  fs::create_directories(cwd / "run");
  write_file_atomic(cwd / "run" / "summary.json", "{}\n");
  const auto rep = sh(env + "\"" + bin.string() + "\" report run", cwd);
  INFO(rep.output);
  CHECK(rep.rc == 0);
  CHECK(rep.output.find("the installed report.py") != std::string::npos);

  // the installed cases/: `ryudo verify pile-dem` reads the installed case file
  write_file_atomic(data / "cases" / "single_pile" / "case1.toml", "schema = 7\n");
  const auto ver = sh(env + "\"" + bin.string() + "\" -q verify pile-dem --seeds 1 --out out", cwd);
  INFO(ver.output);
  CHECK(ver.rc == 2);
  CHECK(ver.output.find((data / "cases" / "single_pile" / "case1.toml").string()) != std::string::npos);
  CHECK(ver.output.find("schema") != std::string::npos);
  fs::remove_all(tmp);
}
