// `ryudo verify` from any folder: the cases from $RYUDO_ROOT, else the source tree the binary was
// built from; every output under --out (nothing in the working folder); a RYUDO_ROOT without cases/
// refused (exit 2) naming it.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/atomic_file.hpp"
#include "tests/test_util.hpp"

namespace fs = std::filesystem;

TEST_CASE("verify pile-dem runs from an empty folder outside the checkout and writes only under --out",
          "[report][verify]") {
  const fs::path cwd = fs::temp_directory_path() / ("ryudo_verify_cwd_" + std::to_string(::getpid()));
  fs::remove_all(cwd);
  fs::create_directories(cwd);
  const fs::path out = fs::absolute("test_out/verify_anywhere");
  fs::remove_all(out);
  auto r = ryudo::test::run_ryudo("-q verify pile-dem --seeds 1 --out " + out.string(), cwd);
  INFO(r.output);
  CHECK((r.rc == 0 || r.rc == 1));  // the check's verdict; 2 would be the input error this test is about
  CHECK(r.output.find("does not exist") == std::string::npos);
  CHECK(fs::exists(out / "verification" / "summary.csv"));
  CHECK(fs::exists(out / "verification" / "pile_dem" / "runs.csv"));
  CHECK(fs::exists(out / "verification" / "pile_dem" / "single_pile_case1" / "summary.json"));
  int left = 0;
  for (auto& e : fs::directory_iterator(cwd)) (void)e, ++left;
  CHECK(left == 0);  // nothing written to the working folder (no ./out)
  fs::remove_all(cwd);

}

TEST_CASE("verify with a RYUDO_ROOT that holds no cases/ is refused naming it", "[report][verify]") {
  setenv("RYUDO_ROOT", "/nonexistent/ryudo", 1);
  auto b = ryudo::test::run_ryudo("verify pile-dem --seeds 1 --out test_out/verify_bad_root");
  unsetenv("RYUDO_ROOT");
  INFO(b.output);
  CHECK(b.rc == 2);
  CHECK(b.output.find("RYUDO_ROOT") != std::string::npos);
  CHECK(b.output.find("/nonexistent/ryudo") != std::string::npos);
}
